// libFuzzer target: any bytes as a .hair file are a model or one hb::Error;
// anything else (another exception, a sanitizer report, a hang) is a bug.
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return hb::fuzz::load_or_refuse(data, size, ".hair", hb::LoadOptions{});
}

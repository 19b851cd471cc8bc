// libFuzzer target: any bytes as a .tfx file (TressFX 4 or 3 binary, or
// TressFX 2 text, told apart by content) are a model or one hb::Error.
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return hb::fuzz::load_or_refuse(data, size, ".tfx", hb::LoadOptions{0.05f, 0, 1});
}

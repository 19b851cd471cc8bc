// libFuzzer target: any bytes as a USC-HairSalon .data file (which has no
// magic, so its reader alone stands between the bytes and the allocations)
// are a model or one hb::Error.
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return hb::fuzz::load_or_refuse(data, size, ".data", hb::LoadOptions{0.05f, 0, 1});
}

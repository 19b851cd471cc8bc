// libFuzzer target: any bytes as a .tfx file are a model or one hb::Error.
#include "core/error.h"
#include "core/hair/load.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string path = hb::fuzz::as_file(data, size, ".tfx");
  try {
    hb::HairModel m = hb::load_model(path, hb::LoadOptions{0.05f, 0, 1});
    (void)hb::catmull_rom_curves(m);
  } catch (const hb::Error&) {
  }
  return 0;
}

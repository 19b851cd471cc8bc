// libFuzzer target: any bytes as a .hair file are a model or one hb::Error;
// anything else (another exception, a sanitizer report, a hang) is a bug.
#include "core/error.h"
#include "core/hair/hair_file.h"
#include "core/hair/load.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string path = hb::fuzz::as_file(data, size, ".hair");
  try {
    hb::HairModel m = hb::load_model(path, hb::LoadOptions{});
    (void)hb::catmull_rom_curves(m);
  } catch (const hb::Error&) {
  }
  return 0;
}

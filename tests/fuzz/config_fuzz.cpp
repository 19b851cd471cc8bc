// libFuzzer target: any bytes as a sweep config parse, or are one hb::Error
// naming a JSON path (or the JSON syntax error).
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "harness/sweep/config.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  nlohmann::json j = nlohmann::json::parse(data, data + size, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return 0;
  try {
    hb::parse_sweep_config(j, "/fuzz/config.json");
  } catch (const hb::Error&) {
  }
  return 0;
}

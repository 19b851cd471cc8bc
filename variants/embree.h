// What the sweep's provenance records about the Embree library itself.
#pragma once

#include <nlohmann/json.hpp>

namespace hb {

/// {"version": "3.13.5", "isa": "AVX512"}: Embree's version and the best ISA
/// it selects on this CPU (parsed from its verbose device banner).
nlohmann::json embree_library_info();

}  // namespace hb

// Every variant by its registry name. A new variant is one file that defines
// a VariantInfo and one line in registry.cpp.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "variants/variant.h"

namespace hb {

struct VariantInfo {
  std::string name;         ///< registry name, e.g. "quant-bt"
  std::string paper_name;   ///< e.g. "Quant(Bθ)"
  std::string description;  ///< one line for `hairbench variants`
  bool uses_theta = false;  ///< built once per θ (else once per model)
  std::function<std::unique_ptr<Variant>()> make;
  /// Returns brute force's hits exactly (all of ours). Embree intersects its
  /// own ribbons: its agreement is measured, not asserted.
  bool exact = true;
};

/// All variants, in the order `hairbench variants` lists them.
const std::vector<VariantInfo>& variant_registry();

/// The variant of that name; an hb::Error listing the known names otherwise.
const VariantInfo& find_variant(const std::string& name);

}  // namespace hb

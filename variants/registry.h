// Every variant by its registry name. A new variant is one file that defines
// a VariantInfo and one line in registry.cpp.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "variants/variant.h"

namespace hb {

/// A key a variant accepts in VariantParams::options (and in a sweep config's
/// variant entry): declared once, with its type and default, beside the variant.
struct VariantOption {
  std::string key;
  std::string type;          ///< "string", "bool" or "integer"
  std::string default_json;  ///< the default as JSON text, e.g. "\"default\"" or "false"
  std::string doc;
  /// The values it may take, as JSON text (e.g. "4", "\"refs\""); empty: any of its type.
  /// A sweep config with another value fails as it is read, not at the build.
  std::vector<std::string> choices = {};
  /// Why `value` is not one this option takes ("expected integer, got …",
  /// "must be one of 4, 8, got 6"), or empty if it is.
  std::string refusal(const nlohmann::json& value) const;
};

struct VariantInfo {
  std::string name;         ///< registry name, e.g. "quant-bt"
  std::string paper_name;   ///< e.g. "Quant(Bθ)"
  std::string description;  ///< one line for `hairbench variants`
  bool uses_theta = false;  ///< built once per θ (else once per model)
  std::function<std::unique_ptr<Variant>()> make;
  /// Returns brute force's hits exactly (all of ours). Embree intersects its
  /// own ribbons: its agreement is measured, not asserted.
  bool exact = true;
  std::vector<VariantOption> options;  ///< what VariantParams::options may hold
};

/// The value of option `key` in `options`, or its declared default; an
/// hb::Error if the variant declares no such key or the value is one the
/// option refuses (VariantOption::refusal).
nlohmann::json option_value(const VariantInfo& info, const nlohmann::json& options, const std::string& key);

/// All variants, in the order `hairbench variants` lists them.
const std::vector<VariantInfo>& variant_registry();

/// The variant of that name; an hb::Error listing the known names otherwise.
const VariantInfo& find_variant(const std::string& name);

}  // namespace hb

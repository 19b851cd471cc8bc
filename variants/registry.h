// Every variant by its registry name. A new variant is one file that defines
// a VariantInfo and one line in registry.cpp.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "variants/variant.h"

namespace hb {

/// The JSON type an option's values have.
enum class OptionType { string, boolean, integer };

/// A key a variant accepts in VariantParams::options, declared once beside
/// the variant: the sweep config's parsing and validation, `sweep --keys` and
/// configs/README.md, `hairbench variants` and `trace`'s command-line flags
/// are all made from this declaration.
struct VariantOption {
  std::string key;
  OptionType type = OptionType::string;
  nlohmann::json default_value;
  std::string doc;
  /// The values it may take; empty: any of its type. A sweep config with
  /// another value fails as it is read, not at the build.
  std::vector<nlohmann::json> choices = {};
  /// Newer than kept results: at its default it is left out of a sweep's
  /// recorded config, so that --resume still takes the folders made before it.
  bool later = false;

  /// "string", "bool" or "integer", as configs/README.md names the type.
  std::string type_name() const;
  /// Its command-line flag: "--" and the key with '-' for '_' (hair_accel: --hair-accel).
  std::string flag() const;
  /// Why `value` is not one this option takes ("expected integer, got …",
  /// "must be one of 4, 8, got 6"), or empty if it is.
  std::string refusal(const nlohmann::json& value) const;
  /// The value of a command-line flag's text: a string as it is, an integer
  /// parsed; throws hb::Error naming the flag if it is not of the type.
  nlohmann::json from_text(const std::string& text) const;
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

/// Every option some registered variant declares, once per key (the first
/// declaration; variants sharing a key declare it alike), with the names of
/// the variants that take it, in registry order.
struct DeclaredOption {
  VariantOption option;
  std::vector<std::string> variants;
};
std::vector<DeclaredOption> declared_options();

/// All variants, in the order `hairbench variants` lists them.
const std::vector<VariantInfo>& variant_registry();

/// The variant of that name; an hb::Error listing the known names otherwise.
const VariantInfo& find_variant(const std::string& name);

}  // namespace hb

#include "variants/registry.h"

#include <algorithm>

#include "core/error.h"

namespace hb {

// One line per variant; each is defined in the file of its name.
VariantInfo aabb_b_variant();
VariantInfo woop_b_variant();
VariantInfo aabb_bt_variant();
VariantInfo woop_bt_variant();
VariantInfo quant_bt_variant();
VariantInfo quant_b_variant();
VariantInfo inner_obb_bt_variant();
VariantInfo quant_anyobb_bt_variant();
VariantInfo embree_variant();
VariantInfo embree_compact_variant();

const std::vector<VariantInfo>& variant_registry() {
  static const std::vector<VariantInfo> all = {
      aabb_b_variant(),  woop_b_variant(),       aabb_bt_variant(),         woop_bt_variant(),
      quant_bt_variant(), quant_b_variant(),      inner_obb_bt_variant(),    quant_anyobb_bt_variant(),
      embree_variant(),   embree_compact_variant(),
  };
  return all;
}

const VariantInfo& find_variant(const std::string& name) {
  for (const VariantInfo& v : variant_registry())
    if (v.name == name) return v;
  std::string known;
  for (const VariantInfo& v : variant_registry()) known += (known.empty() ? "" : ", ") + v.name;
  throw Error("unknown variant '" + name + "'; known variants: " + known);
}

std::string VariantOption::refusal(const nlohmann::json& value) const {
  const bool typed = type == "bool" ? value.is_boolean() : (type == "integer" ? value.is_number_integer() : value.is_string());
  if (!typed) return "expected " + type + ", got " + value.dump();
  if (choices.empty() ||
      std::any_of(choices.begin(), choices.end(), [&](const std::string& c) { return nlohmann::json::parse(c) == value; }))
    return "";
  std::string known;
  for (const std::string& c : choices) known += (known.empty() ? "" : ", ") + c;
  return "must be one of " + known + ", got " + value.dump();
}

nlohmann::json option_value(const VariantInfo& info, const nlohmann::json& options, const std::string& key) {
  for (const VariantOption& o : info.options) {
    if (o.key != key) continue;
    nlohmann::json value = options.contains(key) ? options.at(key) : nlohmann::json::parse(o.default_json);
    if (std::string why = o.refusal(value); !why.empty()) throw Error(info.name + ": option " + key + ": " + why);
    return value;
  }
  throw Error("variant " + info.name + " has no option '" + key + "'");
}

}  // namespace hb

#include "variants/registry.h"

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

nlohmann::json option_value(const VariantInfo& info, const nlohmann::json& options, const std::string& key) {
  if (options.contains(key)) return options.at(key);
  for (const VariantOption& o : info.options)
    if (o.key == key) return nlohmann::json::parse(o.default_json);
  throw Error("variant " + info.name + " has no option '" + key + "'");
}

}  // namespace hb

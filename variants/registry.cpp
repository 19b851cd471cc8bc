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

std::string VariantOption::type_name() const {
  return type == OptionType::boolean ? "bool" : (type == OptionType::integer ? "integer" : "string");
}

std::string VariantOption::flag() const {
  std::string f = "--" + key;
  std::replace(f.begin(), f.end(), '_', '-');
  return f;
}

std::string VariantOption::refusal(const nlohmann::json& value) const {
  const bool typed = type == OptionType::boolean   ? value.is_boolean()
                     : type == OptionType::integer ? value.is_number_integer()
                                                   : value.is_string();
  if (!typed) return "expected " + type_name() + ", got " + value.dump();
  if (choices.empty() || std::find(choices.begin(), choices.end(), value) != choices.end()) return "";
  std::string known;
  for (const nlohmann::json& c : choices) known += (known.empty() ? "" : ", ") + c.dump();
  return "must be one of " + known + ", got " + value.dump();
}

nlohmann::json VariantOption::from_text(const std::string& text) const {
  if (type == OptionType::string) return text;
  if (type == OptionType::boolean) return text.empty() || text == "true";
  size_t used = 0;
  long long v = 0;
  try {
    v = std::stoll(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) throw Error(flag() + ": expected an integer, got '" + text + "'");
  return v;
}

std::vector<DeclaredOption> declared_options() {
  std::vector<DeclaredOption> out;
  for (const VariantInfo& v : variant_registry())
    for (const VariantOption& o : v.options) {
      auto d = std::find_if(out.begin(), out.end(), [&](const DeclaredOption& x) { return x.option.key == o.key; });
      if (d == out.end()) out.push_back({o, {v.name}});
      else d->variants.push_back(v.name);
    }
  return out;
}

nlohmann::json option_value(const VariantInfo& info, const nlohmann::json& options, const std::string& key) {
  for (const VariantOption& o : info.options) {
    if (o.key != key) continue;
    nlohmann::json value = options.contains(key) ? options.at(key) : o.default_value;
    if (std::string why = o.refusal(value); !why.empty()) throw Error(info.name + ": option " + key + ": " + why);
    return value;
  }
  throw Error("variant " + info.name + " has no option '" + key + "'");
}

}  // namespace hb

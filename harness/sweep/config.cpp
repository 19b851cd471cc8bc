#include "harness/sweep/config.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/hair/generate.h"
#include "variants/registry.h"

namespace hb {

namespace fs = std::filesystem;
using nlohmann::json;

const std::vector<ConfigKey>& config_keys() {
  static const std::vector<ConfigKey> keys = {
      {"", "name", "string", "null", "the sweep's name: default output folder results/<name>/ (default: the file's name without .json)"},
      {"", "models", "array", "", "the models, each an object (models[] below)"},
      {"", "variants", "array", "", "variant names, or objects with a name (variants[] below); `hairbench variants` lists them"},
      {"", "rays", "object", "{}", "the ray sets (rays below)"},
      {"", "threads", "integer list", "[0]", "thread counts to trace with, each a separate row (0 = all cores); their timed passes are interleaved"},
      {"", "warmup", "integer", "1", "untimed passes over a ray set before the timed ones"},
      {"", "repetitions", "integer", "5", "timed passes over a ray set: one results row each"},
      {"", "min_pass_seconds", "number", "0", "a timed pass traces the ray set again until it has lasted about this long (to within half a trace); `seconds` and `mrps` are then of one trace, `traces` says how many it took (a pass of a few ms is at the mercy of one hiccup of the machine)"},
      {"", "levels", "integer", "3", "L: each curve or segment is tested as 2^L line pieces"},
      {"", "leaf_size", "integer", "4", "most primitives per BVH leaf (1-16)"},
      {"", "seed", "integer", "1", "seed of the builds' random choices"},
      {"", "reference", "string", "null", "label of the variant whose hits the others are compared with (default: the first)"},
      {"", "paired_with", "string", "null", "label of a variant (e.g. embree) timed beside every other: beside each timed pass of theirs one of it at the same thread count (after it, then before it, in turns), written as `paired_mrps`, so a ratio to it can be taken pass by pass (the analysis bench does)"},
      {"", "heatmaps", "bool", "false", "also write heatmaps/<model>-<variant>[-θ].png of traversal cost per pixel"},
      {"", "renders", "bool", "false", "also write renders/<model>.png, a shaded image of each model"},
      {"models[]", "name", "string", "", "unique name: the `model` column"},
      {"models[]", "generate", "object", "null", "generate the model (models[].generate below); exactly one of generate and file"},
      {"models[]", "file", "string", "null", "model file (.hair, .tfx, .data; the format is told by content), relative to the config file's folder"},
      {"models[]", "style", "string", "null", "the `style` column (default: generate.style, else empty); the analysis draws wavy, curly and fur with the paper's line styles"},
      {"models[]", "radius", "number", "0", "strand radius in model units (required for .tfx and .data; for .hair > 0 replaces the file's thickness)"},
      {"models[]", "densify", "integer", "0", "add this many follower strands around every strand"},
      {"models[]", "model_seed", "integer", "1", "seed of densify"},
      {"models[]", "thetas", "number list", "[]", "θ of Algorithm 1 (model units, each > 0) for the variants built per θ; this or segments_per_curve is required when there are any"},
      {"models[]", "segments_per_curve", "number list", "null", "instead of thetas: segments per curve X (each ≥ 1), built at the θ whose Algorithm 1 segment count is closest to X × curves of this model (a tie goes to fewer segments); the `theta` column holds that θ, `segments_per_curve` X"},
      {"models[]", "up_axis", "string", "\"y\"", "the model's up axis: y (TressFX, the generated models) or z (Cem Yuksel's .hair models)"},
      {"models[]", "front", "string", "null", "the side the model faces, where its default camera stands: +x, -x, +y, -y, +z or -z, across up_axis (default: +z for y up, as the generated models face; +y for z up, as Cem Yuksel's do; TressFX assets face -z)"},
      {"models[]", "camera", "object", "null", "the camera of the coherent rays, renders and heatmaps (models[].camera below); default: framed from the model's front"},
      {"models[].camera", "eye", "number list", "null", "camera position x y z (default: framing the model)"},
      {"models[].camera", "look_at", "number list", "null", "camera target x y z (default: the model's bounding-box centre)"},
      {"models[].camera", "up", "number list", "null", "up vector x y z (default: along up_axis)"},
      {"models[].camera", "fov", "number", "40", "vertical field of view in degrees, in (0, 180)"},
      {"models[].generate", "style", "string", "", "wavy, curly or fur"},
      {"models[].generate", "strands", "integer", "0", "strands to generate (0 = the paper's count: wavy 34000, curly 45000, fur 250000)"},
      {"models[].generate", "seed", "integer", "1", "seed of the generator"},
      {"variants[]", "name", "string", "", "registry name (`hairbench variants`)"},
      {"variants[]", "label", "string", "null", "the `variant` column (default: name); needed to run one variant twice with different options"},
      {"variants[]", "leaf_size", "integer", "null", "most primitives per BVH leaf for this variant (1-16; default: the sweep's leaf_size)"},
      {"variants[]", "fit_memory_of", "string or number", "null", "variants built per θ only: also build this variant at the finest θ whose mem_total does not exceed a budget, found by bisection with real builds (within 1 % of it, or a θ step below 1e-3 of θ): the label of a variant not built per θ (its memory on the same model, e.g. \"embree\") or a number of MB (10^6 bytes); rows as any other, with `fit_memory_of` naming the budget (the label, or e.g. `45.0MB`)"},
      {"variants[]", "fit_memory_share", "number", "1", "with fit_memory_of naming a variant: the budget is this share of its memory, in (0, 1] (e.g. 0.7 for a structure at 70 % of Embree's); the `fit_memory_of` column then reads e.g. `0.7*embree`"},
      {"rays", "coherent", "object or null", "{}", "primary rays of the model's camera in 8×8 tiles; null = not run"},
      {"rays", "incoherent", "object or null", "{}", "one secondary ray per primary hit, uniform directions; null = not run"},
      {"rays.coherent", "width", "integer", "1024", "image width in pixels"},
      {"rays.coherent", "height", "integer", "1024", "image height in pixels"},
      {"rays.incoherent", "width", "integer", "null", "width of the primary image they start from (default: rays.coherent's)"},
      {"rays.incoherent", "height", "integer", "null", "height of that image (default: rays.coherent's)"},
      {"rays.incoherent", "seed", "integer", "1", "seed of the directions"},
      {"rays.incoherent", "tnear", "number", "0", "tnear of the secondary rays (≤ 0: twice the largest strand radius)"},
  };
  return keys;
}

std::string config_keys_markdown() {
  std::ostringstream md;
  std::string_view section = "-";
  for (const ConfigKey& k : config_keys()) {
    if (k.section != section) {
      section = k.section;
      md << "\n### " << (section.empty() ? "top level" : "`" + std::string(section) + "`") << "\n\n"
         << "| key | type | default | meaning |\n|---|---|---|---|\n";
    }
    md << "| `" << k.key << "` | " << k.type << " | " << (k.default_json.empty() ? "required" : "`" + std::string(k.default_json) + "`")
       << " | " << k.doc << " |\n";
  }
  for (const VariantInfo& v : variant_registry()) {
    if (v.options.empty()) continue;
    md << "\n### `variants[]` options of `" << v.name << "`\n\n| key | type | default | meaning |\n|---|---|---|---|\n";
    for (const VariantOption& o : v.options)
      md << "| `" << o.key << "` | " << o.type_name() << " | `" << o.default_value.dump() << "` | " << o.doc << " |\n";
  }
  return md.str();
}

namespace {

/// One JSON object of a config, read against its section's declared keys.
/// Every value read (or defaulted) is recorded in `as_run`.
class Section {
 public:
  Section(const json& j, std::string path, std::string section, const std::string& source,
          std::vector<std::string_view> extra_keys = {})
      : j_(j), path_(std::move(path)), section_(std::move(section)), source_(source) {
    if (!j.is_object()) fail(path_, "expected an object, got " + std::string(j.type_name()));
    for (const auto& [key, v] : j.items()) {
      bool known = std::find(extra_keys.begin(), extra_keys.end(), key) != extra_keys.end();
      for (const ConfigKey& k : config_keys()) known = known || (k.section == section_ && k.key == key);
      if (!known) fail(at(key), "unknown key; known keys here: " + known_keys(extra_keys));
    }
  }

  /// The value of `key`, or its declared default (an error if it is required).
  json get(std::string_view key) {
    const ConfigKey& spec = find(key);
    json v;
    if (j_.contains(key)) {
      v = j_.at(std::string(key));
    } else if (spec.default_json.empty()) {
      fail(at(key), "missing (required)");
    } else {
      v = json::parse(spec.default_json);
    }
    check_type(v, spec.type, at(key), spec.default_json == "null");
    as_run[std::string(key)] = v;
    return v;
  }
  /// Like get, but a key left out is not recorded in as_run: keys added
  /// later keep the as_run (and so --resume) of configs without them.
  json optional(std::string_view key) { return j_.contains(key) ? get(key) : json(); }
  std::string string(std::string_view key) {
    json v = get(key);
    return v.is_null() ? std::string() : v.get<std::string>();
  }
  uint64_t integer(std::string_view key) { return get(key).get<uint64_t>(); }

  std::string at(std::string_view key) const { return path_.empty() ? std::string(key) : path_ + "." + std::string(key); }
  [[noreturn]] void fail(const std::string& path, const std::string& msg) const {
    throw Error(source_ + ": " + path + ": " + msg);
  }

  json as_run = json::object();

 private:
  const ConfigKey& find(std::string_view key) const {
    for (const ConfigKey& k : config_keys())
      if (k.section == section_ && k.key == key) return k;
    throw std::logic_error("undeclared config key " + std::string(section_) + "." + std::string(key));
  }
  std::string known_keys(const std::vector<std::string_view>& extra) const {
    std::string s;
    for (const ConfigKey& k : config_keys())
      if (k.section == section_) s += (s.empty() ? "" : ", ") + std::string(k.key);
    for (std::string_view k : extra) s += ", " + std::string(k);
    return s;
  }
  void check_type(const json& v, std::string_view type, const std::string& path, bool nullable) const {
    if (v.is_null() && (nullable || type.ends_with("or null"))) return;
    auto is_count = [](const json& x) { return x.is_number_unsigned() || (x.is_number_integer() && x.get<int64_t>() >= 0); };
    auto list_of = [&](auto pred, const char* what) {
      if (!v.is_array()) fail(path, std::string("expected a list of ") + what + ", got " + v.type_name());
      for (size_t i = 0; i < v.size(); ++i)
        if (!pred(v[i])) fail(path + "[" + std::to_string(i) + "]", std::string("expected ") + what + ", got " + v[i].dump());
    };
    bool ok = true;
    if (type == "string") ok = v.is_string();
    else if (type == "number") ok = v.is_number();
    else if (type == "string or number") ok = v.is_string() || v.is_number();
    else if (type == "integer") ok = is_count(v);
    else if (type == "bool") ok = v.is_boolean();
    else if (type.starts_with("object")) ok = v.is_object();
    else if (type == "array") ok = v.is_array();
    else if (type == "number list") list_of([](const json& x) { return x.is_number(); }, "numbers");
    else if (type == "integer list") list_of(is_count, "non-negative integers");
    if (!ok) fail(path, "expected " + std::string(type) + (type == "integer" ? " ≥ 0" : "") + ", got " + v.dump());
  }

  json j_;  // a copy: sections are often made from temporaries
  std::string path_;
  std::string section_;
  const std::string& source_;
};

std::string index_path(const std::string& base, size_t i) { return base + "[" + std::to_string(i) + "]"; }

ModelConfig parse_model(const json& j, const std::string& path, const std::string& source, ModelFiles files,
                        json& as_run) {
  Section s(j, path, "models[]", source);
  ModelConfig m;
  m.name = s.string("name");
  if (m.name.empty()) s.fail(s.at("name"), "must not be empty");
  json gen = s.get("generate");
  std::string file = s.string("file");
  if (gen.is_null() == file.empty())
    s.fail(path, "give exactly one of \"generate\" and \"file\"");
  if (!gen.is_null()) {
    Section g(gen, s.at("generate"), "models[].generate", source);
    ModelConfig::Generate out;
    out.style = g.string("style");
    try {
      parse_style(out.style);
    } catch (const Error& e) {
      g.fail(g.at("style"), e.what());
    }
    out.strands = unsigned(g.integer("strands"));
    out.seed = g.integer("seed");
    m.generate = out;
    s.as_run["generate"] = g.as_run;
  } else {
    fs::path p(file);
    if (p.is_relative()) p = fs::path(source).parent_path() / p;
    m.file = p.lexically_normal().string();
    if (files == ModelFiles::must_exist && !fs::exists(m.file)) s.fail(s.at("file"), "no such file: " + m.file);
  }
  m.style = s.string("style");
  if (m.style.empty() && m.generate) m.style = m.generate->style;
  s.as_run["style"] = m.style;
  m.radius = s.get("radius").get<float>();
  if (!(m.radius >= 0)) s.fail(s.at("radius"), "must be ≥ 0");
  m.densify = unsigned(s.integer("densify"));
  m.model_seed = s.integer("model_seed");
  json thetas = s.get("thetas");
  for (size_t i = 0; i < thetas.size(); ++i) {
    float t = thetas[i].get<float>();
    if (!(t > 0) || !std::isfinite(t)) s.fail(index_path(s.at("thetas"), i), "θ must be > 0 and finite, got " + thetas[i].dump());
    if (std::find(m.thetas.begin(), m.thetas.end(), t) != m.thetas.end())
      s.fail(index_path(s.at("thetas"), i), "θ " + thetas[i].dump() + " is listed twice");
    m.thetas.push_back(t);
  }
  json per_curve = s.optional("segments_per_curve");
  if (!per_curve.is_null() && !thetas.empty())
    s.fail(path, "give one of \"thetas\" and \"segments_per_curve\", not both");
  for (size_t i = 0; i < per_curve.size(); ++i) {
    double x = per_curve[i].get<double>();
    if (!(x >= 1) || !std::isfinite(x))
      s.fail(index_path(s.at("segments_per_curve"), i), "must be ≥ 1 and finite (one segment per curve is B), got " + per_curve[i].dump());
    if (std::find(m.segments_per_curve.begin(), m.segments_per_curve.end(), x) != m.segments_per_curve.end())
      s.fail(index_path(s.at("segments_per_curve"), i), per_curve[i].dump() + " is listed twice");
    m.segments_per_curve.push_back(x);
  }
  try {
    m.camera.up_axis = parse_up_axis(s.string("up_axis"));
  } catch (const Error& e) {
    s.fail(s.at("up_axis"), e.what());
  }
  if (std::string front = s.string("front"); !front.empty()) {
    try {
      m.camera.front = parse_side(front);
    } catch (const Error& e) {
      s.fail(s.at("front"), e.what());
    }
    if (dot(*m.camera.front, up_vector(m.camera.up_axis)) != 0.0f)
      s.fail(s.at("front"), "'" + front + "' is along up_axis; the front must lie across it");
  }
  json cam = s.get("camera");
  if (!cam.is_null()) {
    Section c(cam, s.at("camera"), "models[].camera", source);
    auto vec3 = [&](const char* key) -> std::optional<Vec3f> {
      json v = c.get(key);
      if (v.is_null()) return std::nullopt;
      if (v.size() != 3) c.fail(c.at(key), "expected three numbers x y z, got " + v.dump());
      const Vec3f p{v[0].get<float>(), v[1].get<float>(), v[2].get<float>()};
      if (!is_finite(p)) c.fail(c.at(key), "must be finite, got " + v.dump());
      return p;
    };
    m.camera.eye = vec3("eye");
    m.camera.look_at = vec3("look_at");
    m.camera.up = vec3("up");
    m.camera.fov_deg = c.get("fov").get<float>();
    if (!(m.camera.fov_deg > 0.0f && m.camera.fov_deg < 180.0f)) c.fail(c.at("fov"), "must lie in (0, 180) degrees");
    if (m.camera.eye && m.camera.look_at && *m.camera.eye == *m.camera.look_at)
      c.fail(c.at("eye"), "is the point look_at names; the camera would look nowhere");
    if (m.camera.up && !(length(*m.camera.up) > 0.0f)) c.fail(c.at("up"), "must not be zero");
    s.as_run["camera"] = c.as_run;
  }
  // Recorded only when given, so that the configs written before these keys
  // existed keep their as-run config, and their results stay resumable and
  // mergeable; the defaults give the camera those results were made with.
  for (const char* key : {"up_axis", "front", "camera"})
    if (!j.contains(key)) s.as_run.erase(key);
  as_run = s.as_run;
  return m;
}

/// A leaf size, top level or a variant's: what the builder accepts.
void check_leaf_size(const Section& s, unsigned leaf_size) {
  if (leaf_size < 1 || leaf_size > 16) s.fail(s.at("leaf_size"), "must be 1-16");
}

VariantConfig parse_variant(const json& j, const std::string& path, const std::string& source, json& as_run) {
  json obj = j.is_string() ? json{{"name", j}} : j;
  if (!obj.is_object()) throw Error(source + ": " + path + ": expected a variant name or an object, got " + j.dump());
  // Look the variant up first: its declared options are keys of this object too.
  if (!obj.contains("name") || !obj["name"].is_string()) throw Error(source + ": " + path + ".name: missing (required)");
  const VariantInfo* info = nullptr;
  try {
    info = &find_variant(obj["name"].get<std::string>());
  } catch (const Error& e) {
    throw Error(source + ": " + path + ".name: " + e.what());
  }
  std::vector<std::string_view> option_keys;
  for (const VariantOption& o : info->options) option_keys.push_back(o.key);
  Section s(obj, path, "variants[]", source, option_keys);
  VariantConfig v;
  v.name = s.string("name");
  v.label = s.string("label");
  if (v.label.empty()) v.label = v.name;
  s.as_run["label"] = v.label;
  if (json ls = s.get("leaf_size"); !ls.is_null()) {
    v.leaf_size = ls.get<unsigned>();
    check_leaf_size(s, v.leaf_size);
  }
  if (json fit = s.optional("fit_memory_of"); !fit.is_null()) {
    if (!info->uses_theta) s.fail(s.at("fit_memory_of"), v.name + " is not built per θ: only a Bθ variant can be fitted to a memory budget");
    if (fit.is_number()) {
      v.fit_memory_mb = fit.get<double>();
      if (!(*v.fit_memory_mb > 0) || !std::isfinite(*v.fit_memory_mb)) s.fail(s.at("fit_memory_of"), "a budget in MB must be > 0, got " + fit.dump());
      v.fit_memory_of = fit.dump() + "MB";
    } else {
      v.fit_memory_label = fit.get<std::string>();  // checked once every variant is read
      if (v.fit_memory_label.empty()) s.fail(s.at("fit_memory_of"), "must not be empty");
      v.fit_memory_of = v.fit_memory_label;
    }
  }
  if (json share = s.optional("fit_memory_share"); !share.is_null()) {
    if (v.fit_memory_label.empty())
      s.fail(s.at("fit_memory_share"), "needs fit_memory_of naming a variant, whose memory it is a share of");
    v.fit_memory_share = share.get<double>();
    if (!(v.fit_memory_share > 0 && v.fit_memory_share <= 1))
      s.fail(s.at("fit_memory_share"), "must be in (0, 1], got " + share.dump());
    if (v.fit_memory_share != 1) v.fit_memory_of = share.dump() + "*" + v.fit_memory_label;
  }
  for (const VariantOption& o : info->options) {
    json value = obj.contains(o.key) ? obj[o.key] : o.default_value;
    if (std::string why = o.refusal(value); !why.empty()) s.fail(s.at(o.key), why);
    v.options[o.key] = value;
    if (!o.later || value != o.default_value) s.as_run[o.key] = value;
  }
  as_run = s.as_run;
  return v;
}

std::optional<RayKindConfig> parse_rays(Section& rays, std::string_view kind, const RayKindConfig* coherent,
                                        const std::string& source, json& as_run) {
  json j = rays.get(kind);
  if (j.is_null()) return std::nullopt;
  Section s(j, rays.at(kind), "rays." + std::string(kind), source);
  RayKindConfig r;
  json w = s.get("width"), h = s.get("height");
  r.width = w.is_null() ? coherent->width : w.get<unsigned>();
  r.height = h.is_null() ? coherent->height : h.get<unsigned>();
  if (r.width == 0 || r.height == 0) s.fail(rays.at(kind), "width and height must be at least 1");
  if (kind == "incoherent") {
    r.seed = s.integer("seed");
    r.tnear = s.get("tnear").get<float>();
  }
  as_run = s.as_run;
  return r;
}

}  // namespace

SweepConfig parse_sweep_config(const json& j, const std::string& source, ModelFiles files) {
  Section top(j, "", "", source);
  SweepConfig c;
  c.source = source;
  c.name = top.string("name");
  if (c.name.empty()) c.name = fs::path(source).stem().string();
  top.as_run["name"] = c.name;

  json models = top.get("models");
  if (models.empty()) top.fail("models", "at least one model is needed");
  for (size_t i = 0; i < models.size(); ++i) {
    std::string path = index_path("models", i);
    c.models.push_back(parse_model(models[i], path, source, files, top.as_run["models"][i]));
    for (size_t k = 0; k < i; ++k)
      if (c.models[k].name == c.models[i].name)
        top.fail(path + ".name", "'" + c.models[i].name + "' is also models[" + std::to_string(k) + "]'s name");
  }

  json variants = top.get("variants");
  if (variants.empty()) top.fail("variants", "at least one variant is needed");
  bool any_theta = false;
  for (size_t i = 0; i < variants.size(); ++i) {
    std::string path = index_path("variants", i);
    c.variants.push_back(parse_variant(variants[i], path, source, top.as_run["variants"][i]));
    // A variant fitted to a memory budget finds its own θ; only the others need a list.
    any_theta = any_theta || (find_variant(c.variants[i].name).uses_theta && c.variants[i].fit_memory_of.empty());
    for (size_t k = 0; k < i; ++k)
      if (c.variants[k].label == c.variants[i].label)
        top.fail(path, "label '" + c.variants[i].label + "' is also variants[" + std::to_string(k) +
                           "]'s; give one of them a \"label\"");
  }
  if (any_theta)
    for (size_t i = 0; i < c.models.size(); ++i)
      if (c.models[i].thetas.empty() && c.models[i].segments_per_curve.empty())
        top.fail(index_path("models", i) + ".thetas",
                 "empty, and no \"segments_per_curve\", but the config has variants built per θ (not fitted by fit_memory_of); give one of them");
  for (size_t i = 0; i < c.variants.size(); ++i) {
    const VariantConfig& v = c.variants[i];
    if (v.fit_memory_label.empty()) continue;
    std::string path = index_path("variants", i) + ".fit_memory_of";
    auto budget = std::find_if(c.variants.begin(), c.variants.end(), [&](const VariantConfig& x) { return x.label == v.fit_memory_label; });
    if (budget == c.variants.end())
      top.fail(path, "'" + v.fit_memory_label + "' is not the label of a variant in this config, nor a number of MB");
    if (find_variant(budget->name).uses_theta)
      top.fail(path, "'" + v.fit_memory_label + "' is built per θ, so it has no one memory per model; name a variant that is not (e.g. embree)");
  }

  Section rays(top.get("rays"), "rays", "rays", source);
  c.coherent = parse_rays(rays, "coherent", nullptr, source, rays.as_run["coherent"]);
  if (!c.coherent) rays.fail("rays.coherent", "is needed: incoherent rays and renders start from its image");
  c.incoherent = parse_rays(rays, "incoherent", &*c.coherent, source, rays.as_run["incoherent"]);
  top.as_run["rays"] = rays.as_run;

  for (uint64_t t : top.get("threads")) c.threads.push_back(unsigned(t));
  if (c.threads.empty()) top.fail("threads", "at least one thread count is needed");
  c.timing.warmup = unsigned(top.integer("warmup"));
  c.timing.repetitions = unsigned(top.integer("repetitions"));
  if (c.timing.repetitions == 0) top.fail("repetitions", "must be at least 1");
  if (json m = top.optional("min_pass_seconds"); !m.is_null()) {
    c.timing.min_pass_seconds = m.get<double>();
    if (!(c.timing.min_pass_seconds >= 0 && c.timing.min_pass_seconds <= 60))
      top.fail("min_pass_seconds", "must be in [0, 60] seconds, got " + m.dump());
    // The default, stated, keeps the as_run of configs from before the key (--resume, merge).
    if (c.timing.min_pass_seconds == 0) top.as_run.erase("min_pass_seconds");
  }
  c.levels = unsigned(top.integer("levels"));
  c.leaf_size = unsigned(top.integer("leaf_size"));
  check_leaf_size(top, c.leaf_size);
  for (size_t i = 0; i < c.variants.size(); ++i)
    if (c.variants[i].leaf_size == 0) {
      c.variants[i].leaf_size = c.leaf_size;
      top.as_run["variants"][i]["leaf_size"] = c.leaf_size;
    }
  c.seed = top.integer("seed");
  // The variant a top-level key names by its label.
  auto labelled = [&](const char* key, const std::string& label) -> const VariantConfig& {
    auto v = std::find_if(c.variants.begin(), c.variants.end(), [&](const VariantConfig& x) { return x.label == label; });
    if (v == c.variants.end()) top.fail(key, "'" + label + "' is not the label of a variant in this config");
    return *v;
  };
  c.reference = top.string("reference");
  if (c.reference.empty()) c.reference = c.variants.front().label;
  labelled("reference", c.reference);
  top.as_run["reference"] = c.reference;
  c.paired_with = top.string("paired_with");
  if (!c.paired_with.empty() && find_variant(labelled("paired_with", c.paired_with).name).uses_theta)
    top.fail("paired_with", "'" + c.paired_with + "' is built per θ; pair with a variant that is not");
  c.heatmaps = top.get("heatmaps").get<bool>();
  c.renders = top.get("renders").get<bool>();
  c.as_run = top.as_run;
  return c;
}

SweepConfig read_sweep_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open the config");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
    throw Error(path + ": not valid JSON (" + e.what() + ")");
  }
  return parse_sweep_config(j, path);
}

}  // namespace hb

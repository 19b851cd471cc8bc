// A sweep config: which models, θ, variants, ray sets and thread counts a
// sweep runs. Every key, its type and its default is declared once, in
// config_keys() (config.cpp); configs/README.md is generated from that table
// (`hairbench sweep --keys`) and a test keeps the two equal. An unknown key, a
// wrong type or a bad value is an hb::Error naming the file and the JSON path.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/ray/ray_set.h"
#include "harness/pass_timing.h"

namespace hb {

/// One documented key of a section ("" is the top level, "models[]" an
/// element of models, and so on).
struct ConfigKey {
  std::string_view section;
  std::string_view key;
  std::string_view type;          ///< string, number, integer, bool, number list, integer list, object, array
  std::string_view default_json;  ///< the default as JSON text; empty = required
  std::string_view doc;
};

/// Every key a sweep config may hold, by section.
const std::vector<ConfigKey>& config_keys();

/// configs/README.md's key tables, generated from config_keys() and the
/// variants' declared options.
std::string config_keys_markdown();

struct ModelConfig {
  std::string name;   ///< unique in the config; the `model` column
  std::string style;  ///< the `style` column
  std::string file;   ///< absolute or relative to the working directory (resolved from the config's folder)
  struct Generate {
    std::string style;
    unsigned strands = 0;
    uint64_t seed = 1;
  };
  std::optional<Generate> generate;  ///< exactly one of file and generate
  float radius = 0;
  unsigned densify = 0;
  uint64_t model_seed = 1;
  std::vector<float> thetas;
  std::vector<double> segments_per_curve;  ///< instead of thetas: θ found per model (core/curve/theta_search.h)
  CameraSpec camera;  ///< up_axis and the camera object's fields
};

struct VariantConfig {
  std::string label;  ///< the `variant` column (default: name)
  std::string name;   ///< registry name
  nlohmann::json options = nlohmann::json::object();  ///< every declared option, defaults filled in
  unsigned leaf_size = 0;  ///< most primitives per leaf: its own, else the sweep's
  /// The `fit_memory_of` column: a variant's label, or "<MB>MB"; empty: no
  /// build fitted to a memory budget.
  std::string fit_memory_of;
  std::optional<double> fit_memory_mb;  ///< the budget when given as a number
  std::string fit_memory_label;         ///< else the variant whose memory it is
  double fit_memory_share = 1.0;        ///< of that memory (fit_memory_share)
};

struct RayKindConfig {
  unsigned width = 0, height = 0;
  uint64_t seed = 1;
  float tnear = 0;
};

struct SweepConfig {
  std::string name;
  std::string source;  ///< the config file it was read from
  std::vector<ModelConfig> models;
  std::vector<VariantConfig> variants;
  std::optional<RayKindConfig> coherent, incoherent;  ///< absent: that kind is not run
  std::vector<unsigned> threads;
  PassTiming timing;  ///< warmup, repetitions, min_pass_seconds
  unsigned levels = 0, leaf_size = 0;
  uint64_t seed = 1;
  std::string reference;  ///< label of the variant the others' hits are compared with
  std::string paired_with;  ///< label of the variant timed beside every other; empty: none
  bool heatmaps = false, renders = false;
  nlohmann::json as_run;  ///< the config with every default filled in (meta.json's "config")
};

/// Whether parsing checks that model files exist: a sweep needs them; merge
/// only re-reads the plan from a meta.json, wherever the models are.
enum class ModelFiles { must_exist, unchecked };

/// Parses and checks a config; `source` names it in errors and anchors
/// relative paths.
SweepConfig parse_sweep_config(const nlohmann::json& j, const std::string& source,
                               ModelFiles files = ModelFiles::must_exist);

/// Reads and parses a config file.
SweepConfig read_sweep_config(const std::string& path);

}  // namespace hb

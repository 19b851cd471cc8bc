// Pieces every subcommand shares: the model options (MODEL with --radius and
// --densify), the thread count, and JSON output.
#pragma once

#include <CLI/CLI.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/curve/bezier.h"
#include "core/hair/hair_model.h"
#include "core/hair/load.h"
#include "core/ray/ray_set.h"
#include "harness/trace_run.h"

namespace hb::cli {

struct ModelArgs {
  std::string path;
  float radius = 0;
  unsigned densify = 0;
  uint64_t seed = 1;

  void add_to(CLI::App& app);
  HairModel load(LoadReport* report = nullptr) const;
};

/// The camera options of rays and render: the model's up axis and front, and
/// any of eye, target, up vector and field of view replacing the framed camera's.
struct CameraArgs {
  std::vector<float> eye, look_at, up;
  std::string up_axis = "y", front;
  float fov = 40.0f;

  void add_to(CLI::App& app);
  CameraSpec spec() const;
};

/// θ of Algorithm 1 for the variants over Bθ: --theta in model units, or
/// --segments-per-curve X, the θ whose segment count is closest to X × curves
/// on this model (core/curve/theta_search.h). At most one of them.
struct ThetaArgs {
  float theta = 0;  ///< the default, if the command has one
  std::optional<double> segments_per_curve;

  void add_to(CLI::App& app, const std::string& theta_help, bool theta_default = false);
  bool given() const { return theta > 0 || segments_per_curve; }
  /// The θ: --theta's, or the one found for --segments-per-curve on these
  /// curves (printed on stderr with the count it gives).
  float resolve(const std::vector<Curve>& curves) const;
};

/// Adds --threads (0 = all cores) and returns the variable it fills.
void add_threads(CLI::App& app, unsigned& threads);

/// Writes JSON to path ("-" = stdout), pretty-printed.
void write_json(const std::string& path, const nlohmann::json& j);

/// Subcommands, each in harness/commands/<name>.cpp.
void add_generate(CLI::App& app);
void add_info(CLI::App& app);
void add_export_curves(CLI::App& app);
void add_rays(CLI::App& app);
void add_trace(CLI::App& app);
void add_variants(CLI::App& app);
void add_demo(CLI::App& app);
void add_validate(CLI::App& app);
void add_sweep(CLI::App& app);
void add_merge(CLI::App& app);
void add_render(CLI::App& app);
void add_convert(CLI::App& app);

}  // namespace hb::cli

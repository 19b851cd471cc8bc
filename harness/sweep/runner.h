// The sweep loop: for each model (rays made once and shared), for each variant
// and θ (given, found for segments per curve, or fitted to a memory budget by
// bisection over real builds), build once, then for each ray kind and thread count a warm-up, the
// timed repetitions and one counting pass; hits compared with the reference
// variant's on the fly; rows appended to results.csv as each build finishes.
#pragma once

#include <string>
#include <vector>

#include "harness/sweep/config.h"
#include "harness/sweep/results_writer.h"

namespace hb {

/// One build of the sweep: a model, a variant and its θ (+inf for variants
/// over B). A θ found from the model is NaN in the plan and known once the
/// model is loaded: for segments per curve, or to fit the variant's
/// fit_memory_of budget.
struct SweepJob {
  size_t model = 0, variant = 0;
  float theta = 0;
  double segments_per_curve = 0;  ///< the target, 0 = θ given
  bool fit_memory = false;        ///< the build fitted to the variant's fit_memory_of
  std::string key(const SweepConfig& c) const;   ///< build_key of its rows
  std::string label(const SweepConfig& c) const;  ///< "curly-s quant-bt θ=0.025"
};

/// Every build of the config, in run order (model by model; on each, the
/// builds fitted to a memory budget last, after the variants they fit).
std::vector<SweepJob> plan_sweep(const SweepConfig& c);

/// Shard k of n (0 ≤ k < n): every n-th build starting at k, so shards are
/// deterministic, disjoint, cover the plan and mix cheap and costly builds.
std::vector<SweepJob> shard_of(const std::vector<SweepJob>& jobs, unsigned k, unsigned n);

struct SweepOptions {
  std::string out_dir;
  bool resume = false;
  unsigned shard = 0, shards = 1;
};

/// Runs the config into options.out_dir (results.csv, meta.json, summary.md,
/// and heatmaps/ and renders/ when the config asks). An existing folder is
/// refused unless options.resume, which runs only the builds it lacks.
void run_sweep(const SweepConfig& c, const SweepOptions& options);

/// The end-of-sweep table: per model, variant and θ, memory and median MRPS
/// (at the largest thread count) and their ratios to woop-b of that model,
/// then every agreement below 1 − 1e-4 with the reference variant.
std::string summary_table(const std::vector<ResultRow>& rows);

}  // namespace hb

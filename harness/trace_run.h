// Build one variant and trace one ray set: the step the trace command, the
// demo and the sweep loop share.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "harness/pass_timing.h"
#include "variants/registry.h"

namespace hb {

/// Runs f with at most `threads` TBB workers (0 = all cores).
void with_threads(unsigned threads, const std::function<void()>& f);

/// The median (mean of the middle two for an even count); NaN for none.
double median(std::vector<double> v);

/// Name of the pseudo-variant that traces every curve for every ray.
inline constexpr const char* kBruteForce = "brute-force";

struct TraceResult {
  std::vector<Hit> hits;
  std::vector<double> seconds;                 ///< of one trace, per timed repetition
  std::vector<unsigned> traces;                ///< traces of the ray set in each timed repetition
  std::optional<TraversalCounters> counters;   ///< from one counting pass
  double mrps() const;                         ///< median over repetitions
  uint64_t hit_count() const;
};

/// Times `t.repetitions` passes of the uncounted kernel (after `t.warmup`
/// untimed ones) and runs one counting pass, whose hits are returned.
TraceResult trace_rays(const Variant& v, std::span<const Ray> rays, const PassTiming& t);

/// The same at several thread counts (0 = all cores), one result per count in
/// their order, with the timed passes interleaved: `t.warmup` passes at every
/// count, then repetition i at every count before repetition i + 1. A slow
/// spell of a shared machine then falls on all counts alike, so their ratio
/// (thread scaling) is not skewed by when each count happened to run.
///
/// With `paired`, a second variant is timed beside it: its warmup after v's at
/// each count, and beside each of v's timed passes one of its own at the same
/// count, after v's in even repetitions and before it in odd ones (so that
/// neither always inherits the other's caches) and as long (`t.min_pass_seconds`),
/// whose seconds go to paired->seconds[count][repetition]. The
/// ratio of two passes minutes apart carries the machine's drift between
/// them; of two passes side by side, little of it.
struct PairedSeries {
  const Variant* variant = nullptr;
  std::vector<std::vector<double>> seconds;    ///< of one trace, per thread count, per repetition
  std::vector<std::vector<unsigned>> traces;   ///< traces in that pass
};
std::vector<TraceResult> trace_rays_interleaved(const Variant& v, std::span<const Ray> rays, const PassTiming& t,
                                                std::span<const unsigned> threads, PairedSeries* paired = nullptr);

/// Brute force over all curves (timed once).
TraceResult trace_brute_force(const std::vector<Curve>& curves, std::span<const Ray> rays, unsigned levels);

/// 16 hex digits: how a bvh_hash is printed.
std::string hash_hex(uint64_t h);

/// The stats JSON of the trace command (see README).
nlohmann::json stats_json(const std::string& variant, const VariantParams& p, const BuildReport* report,
                          const TraceResult& r, size_t rays);

}  // namespace hb

#include "harness/trace_run.h"

#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "core/intersect/brute_force.h"

namespace hb {

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void with_threads(unsigned threads, const std::function<void()>& f) {
  unsigned n = threads ? threads : unsigned(tbb::info::default_concurrency());
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, n);
  f();
}

std::string hash_hex(uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

double TraceResult::mrps() const {
  double s = median(seconds);
  return s > 0 ? double(hits.size()) / s * 1e-6 : 0.0;
}

uint64_t TraceResult::hit_count() const {
  return uint64_t(std::count_if(hits.begin(), hits.end(), [](const Hit& h) { return h.valid(); }));
}

namespace {

struct Pass {
  double seconds;  ///< of one trace
  unsigned traces;
};

Pass timed_pass(const Variant& v, std::span<const Ray> rays, std::span<Hit> hits, double min_seconds) {
  auto t0 = std::chrono::steady_clock::now();
  unsigned n = 0;
  double s = 0;
  // Another trace while it ends nearer the minimum than the pass now does, so
  // a pass lasts about min_seconds, not up to twice it.
  do {
    v.trace(rays, hits);
    ++n;
    s = seconds_since(t0);
  } while (s + 0.5 * s / n < min_seconds);
  return {s / n, n};
}

void record(TraceResult& r, Pass p) {
  r.seconds.push_back(p.seconds);
  r.traces.push_back(p.traces);
}

/// About a millisecond of untimed work on every thread the pass may use. In an
/// interleaved series a pass follows one at another thread count, and its
/// workers start asleep, or woken on the core the main thread holds, which
/// made such passes read slow (docs/performance.md, 2026-12-14).
void ready_workers(unsigned threads) {
  const int chunks = 32 * int(threads ? threads : unsigned(tbb::info::default_concurrency()));
  tbb::parallel_for(0, chunks, [](int) {
    auto t0 = std::chrono::steady_clock::now();
    while (seconds_since(t0) < 1e-3 / 32) {
    }
  });
}

}  // namespace

TraceResult trace_rays(const Variant& v, std::span<const Ray> rays, const PassTiming& t) {
  TraceResult r;
  r.hits.resize(rays.size());
  for (unsigned i = 0; i < t.warmup; ++i) v.trace(rays, r.hits);
  for (unsigned i = 0; i < t.repetitions; ++i) record(r, timed_pass(v, rays, r.hits, t.min_pass_seconds));
  r.counters = v.trace_counted(rays, r.hits);
  return r;
}

std::vector<TraceResult> trace_rays_interleaved(const Variant& v, std::span<const Ray> rays, const PassTiming& t,
                                                std::span<const unsigned> threads, PairedSeries* paired) {
  std::vector<TraceResult> out(threads.size());
  std::vector<Hit> paired_hits(paired ? rays.size() : 0);
  if (paired) {
    paired->seconds.assign(threads.size(), {});
    paired->traces.assign(threads.size(), {});
  }
  for (size_t k = 0; k < threads.size(); ++k) {
    out[k].hits.resize(rays.size());
    with_threads(threads[k], [&] {
      for (unsigned i = 0; i < t.warmup; ++i) v.trace(rays, out[k].hits);
      if (paired)
        for (unsigned i = 0; i < t.warmup; ++i) paired->variant->trace(rays, paired_hits);
    });
  }
  const double min = t.min_pass_seconds;
  for (unsigned i = 0; i < t.repetitions; ++i)
    for (size_t k = 0; k < threads.size(); ++k)
      with_threads(threads[k], [&] {
        // The pair in turns first and second, so neither always runs after the other.
        ready_workers(threads[k]);
        const bool paired_first = paired && i % 2 == 1;
        auto paired_pass = [&] {
          const Pass p = timed_pass(*paired->variant, rays, paired_hits, min);
          paired->seconds[k].push_back(p.seconds);
          paired->traces[k].push_back(p.traces);
        };
        if (paired_first) paired_pass();
        record(out[k], timed_pass(v, rays, out[k].hits, min));
        if (paired && !paired_first) paired_pass();
      });
  for (size_t k = 0; k < threads.size(); ++k)
    with_threads(threads[k], [&] { out[k].counters = v.trace_counted(rays, out[k].hits); });
  return out;
}

TraceResult trace_brute_force(const std::vector<Curve>& curves, std::span<const Ray> rays, unsigned levels) {
  TraceResult r;
  r.hits.resize(rays.size());
  auto t0 = std::chrono::steady_clock::now();
  brute_force_trace(curves, rays, r.hits, levels);
  r.seconds.push_back(seconds_since(t0));
  r.traces.push_back(1);
  return r;
}

nlohmann::json stats_json(const std::string& variant, const VariantParams& p, const BuildReport* b,
                          const TraceResult& r, size_t rays) {
  using nlohmann::json;
  auto opt = [](const auto& o) -> json { return o ? json(*o) : json(nullptr); };
  json j;
  j["variant"] = variant;
  j["theta"] = std::isfinite(p.theta) ? json(p.theta) : json(nullptr);
  j["levels"] = p.levels;
  j["leaf_size"] = p.leaf_size;
  j["seed"] = p.seed;
  if (b) {
    j["primitives"] = b->primitives;
    j["prim_gen_seconds"] = b->prim_gen_seconds;
    j["build_seconds"] = b->build_seconds;
    j["compress_seconds"] = b->compress_seconds;
    const MemoryBytes& m = b->memory;
    j["memory_bytes"] = {{"aabb", m.aabb}, {"quant", m.quant}, {"obb", m.obb},
                         {"leaf", m.leaf}, {"curves", m.curves}, {"bvh_unsplit", m.bvh_unsplit}, {"total", m.total()}};
    j["nodes"] = {{"aabb", opt(b->aabb_nodes)}, {"quant", opt(b->quant_nodes)}, {"obb", opt(b->obb_nodes)},
                  {"leaves", opt(b->leaves)}};
    j["depth"] = opt(b->depth);
    j["sah_cost"] = opt(b->sah_cost);
    j["bvh_hash"] = b->bvh_hash ? json(hash_hex(*b->bvh_hash)) : json(nullptr);
    j["extra"] = b->extra;
  }
  if (r.counters) {
    j["counters"] = json::object();
    r.counters->for_each([&](const char* name, uint64_t v) { j["counters"][name] = v; });
  } else {
    j["counters"] = nullptr;
  }
  j["rays"] = rays;
  j["hits"] = r.hit_count();
  j["seconds"] = r.seconds;
  j["traces"] = r.traces;
  j["mrps"] = r.mrps();
  return j;
}

}  // namespace hb

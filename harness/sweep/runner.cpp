#include "harness/sweep/runner.h"

#include <tbb/info.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "core/curve/theta_search.h"
#include "core/error.h"
#include "core/hair/densify.h"
#include "core/hair/generate.h"
#include "core/hair/load.h"
#include "harness/agreement.h"
#include "harness/memory.h"
#include "harness/progress.h"
#include "harness/ray_sets.h"
#include "harness/render.h"
#include "harness/sweep/provenance.h"
#include "harness/trace_run.h"

namespace hb {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {
constexpr float kB = std::numeric_limits<float>::infinity();

unsigned resolve_threads(unsigned t) { return t ? t : unsigned(tbb::info::default_concurrency()); }

std::string fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}
}  // namespace

std::string SweepJob::key(const SweepConfig& c) const {
  return build_key(c.models[model].name, c.variants[variant].label,
                   build_target(theta_text(theta), segments_per_curve > 0 ? number_text(segments_per_curve) : "",
                                fit_memory ? c.variants[variant].fit_memory_of : ""));
}

std::string SweepJob::label(const SweepConfig& c) const {
  std::string s = c.models[model].name + " " + c.variants[variant].label;
  if (fit_memory) s += " fit_memory_of " + c.variants[variant].fit_memory_of;
  if (segments_per_curve > 0) s += " " + number_text(segments_per_curve) + " segments/curve";
  return std::isfinite(theta) ? s + " θ=" + theta_text(theta) : s;
}

std::vector<SweepJob> plan_sweep(const SweepConfig& c) {
  constexpr float kFound = std::numeric_limits<float>::quiet_NaN();
  std::vector<SweepJob> jobs;
  for (size_t m = 0; m < c.models.size(); ++m) {
    for (size_t v = 0; v < c.variants.size(); ++v) {
      if (!find_variant(c.variants[v].name).uses_theta) {
        jobs.push_back({m, v, kB});
        continue;
      }
      for (float t : c.models[m].thetas) jobs.push_back({m, v, t});
      for (double x : c.models[m].segments_per_curve) jobs.push_back({m, v, kFound, x});
    }
    // After every variant whose memory they may fit.
    for (size_t v = 0; v < c.variants.size(); ++v)
      if (!c.variants[v].fit_memory_of.empty()) jobs.push_back({m, v, kFound, 0, true});
  }
  return jobs;
}

std::vector<SweepJob> shard_of(const std::vector<SweepJob>& jobs, unsigned k, unsigned n) {
  if (n == 0 || k >= n) throw Error("shard " + std::to_string(k) + "/" + std::to_string(n) + ": need 0 ≤ K < N");
  std::vector<SweepJob> out;
  for (size_t i = k; i < jobs.size(); i += n) out.push_back(jobs[i]);
  return out;
}

namespace {

HairModel load_model_config(const ModelConfig& m) {
  if (!m.generate) return load_model(m.file, LoadOptions{m.radius, m.densify, m.model_seed});
  HairModel h = generate_hair(parse_style(m.generate->style), m.generate->strands, m.generate->seed);
  if (m.radius > 0)
    for (Vec4f& p : h.points) p.w = m.radius;
  if (m.densify > 0) {
    DensifyOptions d;
    d.per_guide = m.densify;
    d.seed = m.model_seed;
    h = densify(h, d);
  }
  return h;
}

struct RaySet {
  RayKind kind;
  std::vector<Ray> rays;
};

/// Everything the builds of one model share.
struct ModelRun {
  std::shared_ptr<const std::vector<Curve>> curves;
  Camera camera;  ///< of the coherent rays, renders and heatmaps
  std::vector<RaySet> sets;
  std::map<RayKind, std::vector<Hit>> reference;  ///< the reference variant's hits
  std::unique_ptr<Variant> paired;                ///< the paired_with variant, built once per model
  std::unique_ptr<SegmentCounter> counter;        ///< Algorithm 1's count at any θ, when a θ is found
  std::map<double, float> theta_for;              ///< segments per curve → θ
  std::map<std::string, uint64_t> memory;         ///< mem_total of the variants not built per θ, by label
};

double mrps_of(size_t rays, double seconds) { return seconds > 0 ? double(rays) / seconds * 1e-6 : 0.0; }

VariantParams params_of(const SweepConfig& c, const VariantConfig& v, float theta) {
  VariantParams p;
  p.theta = theta;
  p.levels = c.levels;
  p.leaf_size = v.leaf_size;
  p.seed = c.seed;
  p.options = v.options;
  return p;
}

RaySetConfig ray_config(const SweepConfig& c, RayKind kind, const Camera& camera) {
  const RayKindConfig& k = kind == RayKind::coherent ? *c.coherent : *c.incoherent;
  RaySetConfig rc;
  rc.camera = camera;
  rc.width = k.width;
  rc.height = k.height;
  rc.seed = k.seed;
  rc.tnear = k.tnear;
  rc.levels = c.levels;
  return rc;
}

class Runner {
 public:
  Runner(const SweepConfig& c, const SweepOptions& o) : c_(c), o_(o), results_((fs::path(o.out_dir) / "results.csv").string()) {}

  void run() {
    prepare_folder();
    std::set<std::string> done;
    for (const ResultRow& r : results_.rows()) done.insert(build_key(r));
    const std::vector<SweepJob> mine = shard_of(plan_sweep(c_), o_.shard, o_.shards);
    std::vector<SweepJob> todo;
    for (const SweepJob& j : mine)
      if (!done.count(j.key(c_))) todo.push_back(j);
    const size_t total_builds = mine.size();
    if (todo.size() < total_builds)
      std::fprintf(stderr, "sweep %s: resuming, %zu of %zu builds already in %s\n", c_.name.c_str(),
                   total_builds - todo.size(), total_builds, results_.path().c_str());
    build_threads_ = 0;
    for (unsigned t : c_.threads) build_threads_ = std::max(build_threads_, resolve_threads(t));

    Progress progress(todo.size() + (c_.renders ? c_.models.size() : 0));
    progress_ = &progress;
    for (size_t m = 0; m < c_.models.size(); ++m) {
      std::vector<SweepJob> jobs;
      for (const SweepJob& j : todo)
        if (j.model == m) jobs.push_back(j);
      bool render = c_.renders && !fs::exists(render_path(m));
      if (jobs.empty() && !render) continue;
      run_model(m, jobs, render);
    }
    progress.done();
    progress_ = nullptr;
    finish_meta();
    std::string summary = summary_table(results_.rows());
    write_file_atomically((fs::path(o_.out_dir) / "summary.md").string(), summary);
    std::fputs(summary.c_str(), stdout);
    std::fprintf(stderr, "sweep %s: %zu rows in %s\n", c_.name.c_str(), results_.rows().size(), results_.path().c_str());
  }

 private:
  /// Creates the folder and meta.json, or checks that --resume continues the same sweep.
  void prepare_folder() {
    fs::path dir(o_.out_dir), meta = dir / "meta.json";
    json shard = {{"k", o_.shard}, {"n", o_.shards}};
    json git;  // of this run
    if (fs::exists(dir)) {
      if (!o_.resume)
        throw Error(o_.out_dir + ": already exists; pass --resume to complete that sweep, or choose another --out");
      if (!fs::exists(meta)) throw Error(o_.out_dir + ": --resume, but it has no meta.json: not a sweep folder");
      std::ifstream in(meta);
      try {
        meta_ = json::parse(in);
      } catch (const json::parse_error& e) {
        throw Error(meta.string() + ": not valid JSON (" + e.what() + ")");
      }
      if (meta_.value("config", json()) != c_.as_run)
        throw Error(o_.out_dir + ": --resume with a config that differs from the one this folder was run with "
                    "(meta.json \"config\"); resume with the same config or choose another --out");
      if (meta_.value("shard", json()) != shard)
        throw Error(o_.out_dir + ": --resume as shard " + shard.dump() + ", but the folder is shard " +
                    meta_.value("shard", json()).dump());
      if (fs::exists(results_.path())) results_.load();
      git = git_provenance();
    } else {
      fs::create_directories(dir);
      meta_ = provenance();
      meta_["config"] = c_.as_run;
      meta_["config_file"] = c_.source;
      meta_["shard"] = shard;
      meta_["start"] = iso_time_now();
      meta_["end"] = nullptr;
      meta_["runs"] = json::array();
      write_results(results_.path(), {});
      git = meta_["git"];
    }
    meta_["runs"].push_back({{"start", iso_time_now()}, {"end", nullptr}, {"host", host_name()}, {"git", git}});
    write_meta();
  }
  void write_meta() { write_file_atomically((fs::path(o_.out_dir) / "meta.json").string(), meta_.dump(2) + "\n"); }
  void finish_meta() {
    meta_["end"] = iso_time_now();
    meta_["runs"].back()["end"] = meta_["end"];
    write_meta();
  }

  std::string render_path(size_t m) const { return (fs::path(o_.out_dir) / "renders" / (c_.models[m].name + ".png")).string(); }

  void run_model(size_t m, std::vector<SweepJob> jobs, bool render) {
    const ModelConfig& mc = c_.models[m];
    std::string where = "models[" + std::to_string(m) + "] (" + mc.name + ")";
    ModelRun run;
    try {
      run.curves = std::make_shared<const std::vector<Curve>>(catmull_rom_curves(load_model_config(mc)));
      run.camera = camera_for(curves_bounds(*run.curves), mc.camera);
    } catch (const Error& e) {
      throw Error(c_.source + ": " + where + ": " + e.what());
    }
    progress_->note(mc.name + ": " + std::to_string(run.curves->size()) + " curves");
    if (!mc.segments_per_curve.empty() || std::any_of(jobs.begin(), jobs.end(), [](const SweepJob& j) { return j.fit_memory; })) {
      with_threads(build_threads_, [&] { run.counter = std::make_unique<SegmentCounter>(*run.curves); });
      for (size_t k = 0; k < mc.segments_per_curve.size(); ++k) {
        const double x = mc.segments_per_curve[k];
        ThetaForCount found;
        try {
          found = theta_for_segments_per_curve(*run.counter, x);
        } catch (const Error& e) {
          throw Error(c_.source + ": " + where + ".segments_per_curve[" + std::to_string(k) + "]: " + e.what());
        }
        run.theta_for[x] = found.theta;
        progress_->note(mc.name + ": " + number_text(x) + " segments per curve: θ=" + theta_text(found.theta) + ", " +
                        std::to_string(found.segments) + " segments");
      }
      for (SweepJob& j : jobs)
        if (j.segments_per_curve > 0) j.theta = run.theta_for.at(j.segments_per_curve);
    }
    with_threads(build_threads_, [&] {
      for (RayKind kind : {RayKind::coherent, RayKind::incoherent})
        if (kind == RayKind::coherent ? bool(c_.coherent) : bool(c_.incoherent))
          run.sets.push_back({kind, make_rays(*run.curves, kind, ray_config(c_, kind, run.camera))});
    });
    if (render) {
      progress_->start(mc.name + " render");
      with_threads(build_threads_, [&] { render_shaded(*run.curves, ray_config(c_, RayKind::coherent, run.camera), render_path(m)); });
      progress_->finish(render_path(m));
    }
    if (jobs.empty()) return;

    // The reference variant's build runs first; if this run does not have it
    // (another shard's, or done before --resume), it is built for its hits only.
    SweepJob ref = reference_job(m);
    auto it = std::find_if(jobs.begin(), jobs.end(), [&](const SweepJob& j) { return j.key(c_) == ref.key(c_); });
    if (it != jobs.end()) {
      std::rotate(jobs.begin(), it, it + 1);
    } else {
      progress_->note(mc.name + ": building the reference " + ref.label(c_) + " for its hits");
      if (ref.segments_per_curve > 0) ref.theta = run.theta_for.at(ref.segments_per_curve);
      std::unique_ptr<Variant> v = build(ref, run).variant;
      with_threads(build_threads_, [&] {
        for (const RaySet& s : run.sets) {
          std::vector<Hit>& hits = run.reference[s.kind];
          hits.resize(s.rays.size());
          v->trace(s.rays, hits);
        }
      });
    }
    if (!c_.paired_with.empty()) {
      SweepJob p = job_of(m, c_.paired_with);
      progress_->note(mc.name + ": building " + p.label(c_) + " to time beside every variant (paired_with)");
      run.paired = build(p, run).variant;
    }
    for (SweepJob& j : jobs) {
      if (j.fit_memory) j.theta = fit_memory_theta(j, run);
      progress_->start(j.label(c_));
      std::vector<ResultRow> rows = run_job(j, run);
      results_.append(rows);
      progress_->finish(result_text(rows));
    }
  }

  /// The job of the variant labelled `label` on model m (its first θ, or
  /// first segments per curve, if it has any).
  SweepJob job_of(size_t m, const std::string& label) const {
    for (const SweepJob& j : plan_sweep(c_))
      if (j.model == m && c_.variants[j.variant].label == label && !j.fit_memory) return j;
    throw std::logic_error("variant '" + label + "' not in config");
  }

  /// mem_total in bytes that a fit_memory_of build must not exceed: a number
  /// of MB, or the named variant's memory on this model, from its build in
  /// this run, from results.csv (--resume), else from a build for it alone.
  double memory_budget(const SweepJob& j, ModelRun& run) {
    const VariantConfig& vc = c_.variants[j.variant];
    if (vc.fit_memory_mb) return *vc.fit_memory_mb * 1e6;
    const std::string& of = vc.fit_memory_label;
    if (!run.memory.count(of))
      for (const ResultRow& r : results_.rows())
        if (r.get("model") == c_.models[j.model].name && r.get("variant") == of)
          run.memory[of] = std::stoull(r.get("mem_total"));
    if (!run.memory.count(of)) {
      SweepJob budget = job_of(j.model, of);
      progress_->note(c_.models[j.model].name + ": building " + budget.label(c_) + " for its memory (fit_memory_of)");
      run.memory[of] = build(budget, run).variant->report().memory.total();
    }
    return vc.fit_memory_share * double(run.memory.at(of));
  }

  /// The finest θ whose build's mem_total fits the budget: bisection over θ
  /// (geometric, θ spans decades) between the coarsest θ (B) and the finest
  /// count, with real builds; a θ giving a count already built reuses its
  /// memory, as equal counts are equal segment sets. Stops within 1 % of the
  /// budget or when the θ step is below 1e-3 of θ. Memory is assumed to grow
  /// as θ shrinks; where it does not, the θ found fits but a finer one may too.
  float fit_memory_theta(const SweepJob& j, ModelRun& run) {
    const VariantConfig& vc = c_.variants[j.variant];
    const std::string what = c_.models[j.model].name + " " + vc.label + " fit_memory_of " + vc.fit_memory_of;
    const double budget = memory_budget(j, run);
    const SegmentCounter& counter = *run.counter;
    std::map<size_t, uint64_t> by_count;
    auto memory = [&](float theta) {
      const size_t n = counter.count(theta);
      if (auto it = by_count.find(n); it != by_count.end()) return it->second;
      const uint64_t bytes = build({j.model, j.variant, theta}, run).variant->report().memory.total();
      progress_->note(what + " (" + fixed(budget * 1e-6, 2) + " MB): θ=" + theta_text(theta) + ", " + std::to_string(n) +
                      " segments: " + fixed(double(bytes) * 1e-6, 2) + " MB, " + (double(bytes) <= budget ? "fits" : "over"));
      return by_count[n] = bytes;
    };
    const size_t curves = counter.curves(), finest = counter.finest_count();
    float hi = counter.finest_theta_with_at_most(curves);  // the smallest θ giving B
    if (double(memory(hi)) > budget)
      throw Error(c_.source + ": variants[" + std::to_string(j.variant) + "] (" + vc.label + ") on " + c_.models[j.model].name +
                  ": no θ fits fit_memory_of " + vc.fit_memory_of + " (" + fixed(budget * 1e-6, 2) + " MB): the coarsest θ=" +
                  theta_text(hi) + " (one segment per curve) takes " + fixed(double(memory(hi)) * 1e-6, 2) + " MB");
    if (finest == curves) return hi;
    float lo = counter.finest_theta_with_at_most(finest - 1) / 2;  // gives the finest count
    if (double(memory(lo)) <= budget) return lo;
    while (double(memory(hi)) < 0.99 * budget && hi - lo >= 1e-3f * hi) {  // memory(lo) > budget ≥ memory(hi)
      const float mid = std::sqrt(lo) * std::sqrt(hi);
      const size_t n = counter.count(mid);
      if (n == counter.count(hi)) hi = mid;
      else if (n == counter.count(lo)) lo = mid;
      else (double(memory(mid)) <= budget ? hi : lo) = mid;
    }
    return counter.finest_theta_with_at_most(counter.count(hi));  // the same segments, the smallest θ
  }
  SweepJob reference_job(size_t m) const { return job_of(m, c_.reference); }

  /// A built variant and the peak resident memory its build added to the
  /// process (bytes): the kernel's high-water mark, reset before the build,
  /// minus the resident size before it; 0 where /proc cannot reset it.
  struct Built {
    std::unique_ptr<Variant> variant;
    uint64_t peak_bytes = 0;
  };

  Built build(const SweepJob& j, const ModelRun& run) const {
    const VariantConfig& vc = c_.variants[j.variant];
    Built out{find_variant(vc.name).make()};
    try {
      reset_peak_rss();
      uint64_t before = status_bytes("VmRSS:");
      naming_out_of_memory("building " + j.label(c_) + " over " + std::to_string(run.curves->size()) + " curves", [&] {
        with_threads(build_threads_, [&] { out.variant->build(run.curves, params_of(c_, vc, j.theta)); });
      });
      uint64_t peak = status_bytes("VmHWM:");
      out.peak_bytes = peak > before ? peak - before : 0;
    } catch (const OutOfMemory&) {
      throw;
    } catch (const Error& e) {
      throw Error(c_.source + ": variants[" + std::to_string(j.variant) + "] (" + vc.label + ") on " +
                  c_.models[j.model].name + ": " + e.what());
    }
    return out;
  }

  std::vector<ResultRow> run_job(const SweepJob& j, ModelRun& run) {
    const ModelConfig& mc = c_.models[j.model];
    const VariantConfig& vc = c_.variants[j.variant];
    Built built = build(j, run);
    const std::unique_ptr<Variant>& v = built.variant;
    const BuildReport& b = v->report();
    bool is_reference = j.key(c_) == reference_job(j.model).key(c_);

    ResultRow base;
    base.set("model", mc.name);
    base.set("style", mc.style);
    base.set("curves", uint64_t(run.curves->size()));
    base.set("segments", b.primitives);
    base.set("variant", vc.label);
    base.set("base_variant", vc.name);
    base.set("theta", theta_text(j.theta));
    if (j.segments_per_curve > 0) base.set("segments_per_curve", number_text(j.segments_per_curve));
    if (j.fit_memory) base.set("fit_memory_of", vc.fit_memory_of);
    base.set("build_s", b.build_seconds);
    base.set("prim_gen_s", b.prim_gen_seconds);
    base.set("compress_s", b.compress_seconds);
    base.set("build_threads", uint64_t(build_threads_));
    if (built.peak_bytes) base.set("build_peak_mem", built.peak_bytes);
    const MemoryBytes& mem = b.memory;
    if (!find_variant(vc.name).uses_theta) run.memory[vc.label] = mem.total();
    base.set("mem_aabb", mem.aabb);
    base.set("mem_quant", mem.quant);
    base.set("mem_obb", mem.obb);
    base.set("mem_leaf", mem.leaf);
    base.set("mem_curves", mem.curves);
    base.set("mem_bvh", mem.bvh_unsplit);
    base.set("mem_total", mem.total());
    auto opt = [&](const char* col, const auto& o) {
      if (o) base.set(col, uint64_t(*o));
    };
    opt("nodes_aabb", b.aabb_nodes);
    opt("nodes_quant", b.quant_nodes);
    opt("nodes_obb", b.obb_nodes);
    opt("leaves", b.leaves);
    opt("depth", b.depth);
    if (b.bvh_hash) base.set("bvh_hash", hash_hex(*b.bvh_hash));
    base.set("levels", uint64_t(c_.levels));
    base.set("leaf_size", uint64_t(vc.leaf_size));
    base.set("seed", c_.seed);
    base.set("options", vc.options.empty() ? std::string() : vc.options.dump());
    base.set("host", host_name());

    std::vector<ResultRow> rows;
    for (const RaySet& s : run.sets) {
      // Every thread count is timed in one interleaved series (trace_rays_interleaved),
      // so thread scaling compares passes that ran side by side.
      std::vector<unsigned> counts;
      std::string count_text;
      for (unsigned t : c_.threads) {
        counts.push_back(resolve_threads(t));
        count_text += (count_text.empty() ? " " : "+") + std::to_string(counts.back()) + "t";
      }
      progress_->start(j.label(c_) + " " + ray_kind_name(s.kind) + count_text);
      // The paired_with variant, if any, timed beside every other (not itself).
      PairedSeries paired;
      paired.variant = run.paired && vc.label != c_.paired_with ? run.paired.get() : nullptr;
      std::vector<TraceResult> results =
          trace_rays_interleaved(*v, s.rays, c_.timing, counts, paired.variant ? &paired : nullptr);
      for (size_t k = 0; k < counts.size(); ++k) {
        const unsigned threads = counts[k];
        const TraceResult& r = results[k];
        if (is_reference && !run.reference.count(s.kind)) run.reference[s.kind] = r.hits;
        Agreement a = compare_hits(run.reference.at(s.kind), r.hits, 0);
        for (unsigned rep = 0; rep < r.seconds.size(); ++rep) {
          ResultRow row = base;
          row.set("ray_kind", std::string(ray_kind_name(s.kind)));
          row.set("rays", uint64_t(s.rays.size()));
          row.set("threads", uint64_t(threads));
          row.set("rep", uint64_t(rep));
          row.set("seconds", r.seconds[rep]);
          row.set("traces", uint64_t(r.traces[rep]));
          row.set("mrps", mrps_of(s.rays.size(), r.seconds[rep]));
          if (paired.variant) {
            row.set("paired_variant", c_.paired_with);
            row.set("paired_mrps", mrps_of(s.rays.size(), paired.seconds[k][rep]));
          }
          if (r.counters) r.counters->for_each([&](const char* name, uint64_t v) { row.set(name, v); });
          row.set("hits", r.hit_count());
          row.set("hit_rate", s.rays.empty() ? 0.0 : double(r.hit_count()) / double(s.rays.size()));
          row.set("agree_rate", a.hit_miss_rate());
          row.set("agree_exact", a.exact_rate());
          rows.push_back(std::move(row));
        }
      }
      if (c_.heatmaps && s.kind == RayKind::coherent && has_counters(*v)) {
        fs::path file = fs::path(o_.out_dir) / "heatmaps" /
                        (mc.name + "-" + vc.label + (std::isfinite(j.theta) ? "-" + theta_text(j.theta) : "") + (j.fit_memory ? "-fit" : "") + ".png");
        with_threads(build_threads_, [&] { render_heatmap(*v, *run.curves, ray_config(c_, RayKind::coherent, run.camera), 0, file.string()); });
      }
    }
    return rows;
  }

  /// Whether the variant has traversal counters (a heatmap needs them): asked
  /// through an empty batch.
  static bool has_counters(const Variant& v) {
    Hit h;
    Ray none{};
    return v.trace_counted(std::span<const Ray>(&none, 0), std::span<Hit>(&h, 0)).has_value();
  }

  std::string result_text(const std::vector<ResultRow>& rows) const {
    std::string s = fixed(std::stod(rows.front().get("mem_total")) * 1e-6, 2) + " MB";
    for (const char* kind : {"coherent", "incoherent"}) {
      std::vector<double> mrps;
      for (const ResultRow& r : rows)
        if (r.get("ray_kind") == kind && std::stoul(r.get("threads")) == build_threads_) mrps.push_back(std::stod(r.get("mrps")));
      if (mrps.empty()) continue;
      s += std::string(", ") + (kind[0] == 'c' ? "coh " : "incoh ") + fixed(median(mrps), 2) + " MRPS";
    }
    return s;
  }

  const SweepConfig& c_;
  const SweepOptions& o_;
  ResultsFile results_;
  json meta_;
  unsigned build_threads_ = 1;
  Progress* progress_ = nullptr;
};

}  // namespace

void run_sweep(const SweepConfig& c, const SweepOptions& options) { Runner(c, options).run(); }

std::string summary_table(const std::vector<ResultRow>& rows) {
  // One entry per build, in first-seen order.
  struct Build {
    std::string model, variant, theta, segments;
    double mem = 0;
    std::map<std::string, std::vector<double>> mrps = {};  ///< by ray kind, at the largest thread count
    std::map<std::string, double> agree = {};
  };
  unsigned max_threads = 0;
  for (const ResultRow& r : rows) max_threads = std::max(max_threads, unsigned(std::stoul(r.get("threads"))));
  std::vector<Build> builds;
  std::map<std::string, size_t> index;
  for (const ResultRow& r : rows) {
    auto [it, fresh] = index.emplace(build_key(r), builds.size());
    std::string theta = r.get("theta");
    if (!r.get("segments_per_curve").empty()) theta += " (" + r.get("segments_per_curve") + "/curve)";
    if (!r.get("fit_memory_of").empty()) theta += " (fits " + r.get("fit_memory_of") + ")";
    if (fresh) builds.push_back({r.get("model"), r.get("variant"), theta, r.get("segments"), std::stod(r.get("mem_total"))});
    Build& b = builds[it->second];
    if (unsigned(std::stoul(r.get("threads"))) == max_threads) b.mrps[r.get("ray_kind")].push_back(std::stod(r.get("mrps")));
    b.agree[r.get("ray_kind")] = std::stod(r.get("agree_rate"));
  }
  auto find = [&](const std::string& model, const std::string& variant) -> const Build* {
    auto it = index.find(build_key(model, variant, ""));
    return it == index.end() ? nullptr : &builds[it->second];
  };
  // Ratios to the variant the sweep times beside every other (paired_with),
  // else to the paper's Woop(B), the reference of its figures.
  std::string base = "woop-b";
  for (const ResultRow& r : rows)
    if (!r.get("paired_variant").empty()) base = r.get("paired_variant");
  std::ostringstream out;
  out << "\n## Summary (" << max_threads << " threads; MRPS: median over repetitions; × : relative to " << base
      << ")\n\n"
      << "| model | variant | θ | primitives | memory MB | × | coherent MRPS | × | incoherent MRPS | × |\n"
      << "|---|---|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const Build& b : builds) {
    const Build* ref = find(b.model, base);
    auto ratio = [&](double v, double r) { return ref && r > 0 && std::isfinite(v) ? fixed(v / r, 2) : std::string(); };
    auto mrps = [&](const Build& x, const char* k) { return x.mrps.count(k) ? median(x.mrps.at(k)) : std::nan(""); };
    out << "| " << b.model << " | " << b.variant << " | " << b.theta << " | " << b.segments << " | "
        << fixed(b.mem * 1e-6, 2) << " | " << ratio(b.mem, ref ? ref->mem : 0);
    for (const char* k : {"coherent", "incoherent"}) {
      double v = mrps(b, k);
      out << " | " << (std::isfinite(v) ? fixed(v, 2) : "") << " | " << ratio(v, ref ? mrps(*ref, k) : 0);
    }
    out << " |\n";
  }
  bool header = false;
  for (const Build& b : builds)
    for (const auto& [kind, rate] : b.agree)
      if (rate < 1 - 1e-4) {
        if (!header) out << "\nHit/miss disagreement with the reference variant above 1e-4:\n\n";
        header = true;
        out << "- " << b.model << " " << b.variant << (b.theta.empty() ? "" : " θ=" + b.theta) << ", " << kind
            << ": " << fixed((1 - rate) * 100, 3) << "% of rays\n";
      }
  if (!header) out << "\nEvery variant agrees with the reference on hit/miss for all but at most 1e-4 of the rays.\n";
  return out.str();
}

}  // namespace hb

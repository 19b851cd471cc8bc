// hairbench trace: build one variant, trace a ray file, write hits and stats.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <utility>
#include <vector>

#include <tbb/info.h>

#include "core/error.h"

#include "harness/cli.h"
#include "harness/memory.h"
#include "core/ray/ray_set.h"
#include "harness/trace_run.h"

// scripts/count-instructions runs callgrind with instrumentation off until
// the trace (--instr-atstart=no), so the build runs several times faster
// under it; outside valgrind the request is a few no-op instructions.
#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#define HB_START_INSTRUMENTATION() CALLGRIND_START_INSTRUMENTATION
#else
#define HB_START_INSTRUMENTATION() ((void)0)
#endif

namespace hb::cli {

void add_trace(CLI::App& app) {
  struct Args {
    ModelArgs model;
    std::string variant, rays, out, stats;
    VariantParams params;
    ThetaArgs theta;
    unsigned threads = 0;
    PassTiming timing;
    /// The variants' own options by key, as given on the command line.
    std::map<std::string, std::string> option_text;
    std::map<std::string, bool> option_flag;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("trace", "build a variant over the model, trace a ray file, write the hits");
  args->model.add_to(*sub);
  sub->add_option("--variant", args->variant, "brute-force, or a name from `hairbench variants`")->required();
  args->theta.add_to(*sub, "θ of Algorithm 1 for Bθ variants, model units (this or --segments-per-curve is "
                           "required for them)");
  sub->add_option("--leaf-size", args->params.leaf_size, "most primitives per leaf (1-16)")->capture_default_str();
  sub->add_option("--levels", args->params.levels, "L: 2^L line pieces per curve")->capture_default_str();
  sub->add_option("--seed", args->params.seed, "seed of the build's random choices")->capture_default_str();
  // One flag per option a variant declares (registry.h), made from that
  // declaration; each says which variants take it.
  for (const DeclaredOption& d : declared_options()) {
    const VariantOption& o = d.option;
    const bool ours = std::all_of(d.variants.begin(), d.variants.end(),
                                  [](const std::string& n) { return find_variant(n).exact; });
    std::string who;
    for (const std::string& n : d.variants) who += (who.empty() ? "" : ", ") + n;
    if (ours && d.variants.size() == size_t(std::count_if(variant_registry().begin(), variant_registry().end(),
                                                           [](const VariantInfo& v) { return v.exact; })))
      who = "our BVH variants";
    std::string help = who + " only: " + o.doc + " (default " + o.default_value.dump() + ")";
    if (o.type == OptionType::boolean) sub->add_flag(o.flag(), args->option_flag[o.key], help);
    else sub->add_option(o.flag(), args->option_text[o.key], help);
  }
  sub->add_option("--rays", args->rays, "ray file from `hairbench rays`")->required();
  sub->add_option("--out", args->out, "hit file: float32 t, uint32 curve index per ray")->required();
  sub->add_option("--stats", args->stats, "write build and trace statistics as JSON here");
  sub->add_option("--warmup", args->timing.warmup, "untimed passes before timing")->capture_default_str();
  sub->add_option("--repetitions", args->timing.repetitions, "timed passes (MRPS is their median)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->add_option("--min-pass-seconds", args->timing.min_pass_seconds,
                  "a timed pass traces the rays again until it has lasted about this long (to within half a "
                  "trace); its time is that of one trace (the stats' `traces` says how many it took)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 60.0));
  add_threads(*sub, args->threads);
  sub->callback([args, sub] {
    // A variant option goes to the variant when it declares it; one given to
    // brute force, or to a variant without it, is an error, not ignored.
    // Checked before any file is read.
    const VariantInfo* info = args->variant == kBruteForce ? nullptr : &find_variant(args->variant);
    VariantParams& p = args->params;
    for (const DeclaredOption& d : declared_options()) {
      const VariantOption& o = d.option;
      if (!sub->count(o.flag())) continue;
      const bool declared = info && std::any_of(info->options.begin(), info->options.end(),
                                                [&](const VariantOption& x) { return x.key == o.key; });
      if (!declared)
        throw Error((info ? info->name : std::string(kBruteForce)) + " takes no " + o.flag() +
                    " (see `hairbench trace --help`)");
      p.options[o.key] = o.type == OptionType::boolean ? nlohmann::json(args->option_flag[o.key])
                                                       : o.from_text(args->option_text[o.key]);
    }
    const bool over_bt = info && info->uses_theta;
    if (over_bt && !args->theta.given())
      throw Error("variant " + info->name + " is built over Bθ: give --theta or --segments-per-curve");
    std::vector<Ray> rays = read_rays(args->rays);
    auto curves = std::make_shared<const std::vector<Curve>>(catmull_rom_curves(args->model.load()));
    if (over_bt) p.theta = args->theta.resolve(*curves);
    TraceResult result;
    std::unique_ptr<Variant> v;
    with_threads(args->threads, [&] {
      if (!info) {
        result = trace_brute_force(*curves, rays, p.levels);
        return;
      }
      v = info->make();
      std::ostringstream what;
      what << "building " << info->name;
      if (info->uses_theta) what << " θ=" << p.theta;
      what << " over " << curves->size() << " curves";
      naming_out_of_memory(what.str(), [&] { v->build(curves, p); });
      HB_START_INSTRUMENTATION();  // before trace_rays, whose entry turns collection on
      result = trace_rays(*v, rays, args->timing);
    });
    write_hits(args->out, result.hits);
    nlohmann::json j = stats_json(args->variant, p, v ? &v->report() : nullptr, result, rays.size());
    j["threads"] = args->threads ? args->threads : unsigned(tbb::info::default_concurrency());
    if (over_bt && args->theta.segments_per_curve) j["segments_per_curve"] = *args->theta.segments_per_curve;
    if (!args->stats.empty()) write_json(args->stats, j);
    std::cerr << args->variant << ": " << rays.size() << " rays, " << result.hit_count() << " hits, "
              << result.mrps() << " MRPS\n";
  });
}

void add_variants(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("variants", "list the BVH variants");
  sub->callback([] {
    for (const VariantInfo& v : variant_registry())
      std::cout << v.name << std::string(v.name.size() < 18 ? 18 - v.name.size() : 1, ' ') << v.paper_name
                << ": " << v.description << (v.uses_theta ? " [per θ]" : "") << "\n";
    std::cout << kBruteForce << std::string(18 - std::string(kBruteForce).size(), ' ')
              << "every curve for every ray: the ground truth (trace only)\n";
    // Their options (keys of a sweep config's variant entry), once per set of
    // variants that share them.
    std::cout << "\noptions (keys beside \"name\" in a sweep config's variants[]; `hairbench sweep --keys` "
                 "explains each):\n";
    std::vector<std::pair<std::string, std::string>> groups;  // option list, variant names
    for (const VariantInfo& v : variant_registry()) {
      std::string list;
      for (const VariantOption& o : v.options)
        list += (list.empty() ? "" : ", ") + o.key + " (default " + o.default_value.dump() + ")";
      if (list.empty()) continue;
      auto g = std::find_if(groups.begin(), groups.end(), [&](const auto& x) { return x.first == list; });
      if (g == groups.end()) groups.emplace_back(list, v.name);
      else g->second += ", " + v.name;
    }
    for (const auto& [list, names] : groups) std::cout << "  " << names << ": " << list << "\n";
  });
}

}  // namespace hb::cli

// hairbench validate: trace one ray file with several variants and report,
// for every pair, how far their hits agree.
#include <cstdio>
#include <iostream>

#include "core/error.h"
#include "core/ray/ray_set.h"
#include "harness/agreement.h"
#include "harness/cli.h"
#include "harness/trace_run.h"

namespace hb::cli {

void add_validate(CLI::App& app) {
  struct Args {
    ModelArgs model;
    std::string rays;
    std::vector<std::string> variants;
    ThetaArgs theta{0.025f, {}};
    unsigned levels = 3, threads = 0;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "validate", "trace a ray file with several variants and print their pairwise hit agreement");
  args->model.add_to(*sub);
  sub->add_option("--rays", args->rays, "ray file from `hairbench rays`")->required();
  sub->add_option("--variants", args->variants, "comma-separated variants, brute-force included (default: all registered)")
      ->delimiter(',');
  args->theta.add_to(*sub, "θ for the Bθ variants", true);
  sub->add_option("--levels", args->levels, "L: 2^L line pieces per curve")->capture_default_str();
  sub->add_flag("--json", args->json, "print JSON instead of a table");
  add_threads(*sub, args->threads);
  sub->callback([args] {
    std::vector<Ray> rays = read_rays(args->rays);
    auto curves = std::make_shared<const std::vector<Curve>>(catmull_rom_curves(args->model.load()));
    if (args->variants.empty())
      for (const VariantInfo& v : variant_registry()) args->variants.push_back(v.name);
    const float theta = args->theta.resolve(*curves);
    std::vector<std::vector<Hit>> hits;
    with_threads(args->threads, [&] {
      for (const std::string& name : args->variants) {
        if (name == kBruteForce) {
          hits.push_back(trace_brute_force(*curves, rays, args->levels).hits);
          continue;
        }
        const VariantInfo& info = find_variant(name);
        VariantParams p;
        p.levels = args->levels;
        if (info.uses_theta) p.theta = theta;
        std::unique_ptr<Variant> v = info.make();
        v->build(curves, p);
        hits.push_back(trace_rays(*v, rays, {.warmup = 0, .repetitions = 1}).hits);
        std::cerr << "traced " << name << "\n";
      }
    });
    nlohmann::json out = nlohmann::json::array();
    if (!args->json)
      std::printf("%-16s %-16s %10s %10s %10s %10s\n", "a", "b", "hit/miss", "curve", "t(1e-3)", "exact");
    for (size_t i = 0; i < hits.size(); ++i)
      for (size_t j = i + 1; j < hits.size(); ++j) {
        Agreement g = compare_hits(hits[i], hits[j]);
        nlohmann::json e = g.to_json();
        e["a"] = args->variants[i];
        e["b"] = args->variants[j];
        out.push_back(e);
        if (args->json) continue;
        std::printf("%-16s %-16s %10.6f %10.6f %10.6f %10.6f\n", args->variants[i].c_str(),
                    args->variants[j].c_str(), g.hit_miss_rate(), g.curve_rate(), g.t_rate(), g.exact_rate());
        for (const Agreement::Worst& w : g.worst)
          std::printf("    worst: ray %zu: %s t %g curve %d, %s t %g curve %d\n", w.ray, args->variants[i].c_str(),
                      double(w.t_a), w.curve_a == kNoHit ? -1 : int(w.curve_a), args->variants[j].c_str(),
                      double(w.t_b), w.curve_b == kNoHit ? -1 : int(w.curve_b));
      }
    if (args->json) std::cout << out.dump(2) << "\n";
  });
}

}  // namespace hb::cli

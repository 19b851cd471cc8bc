// hairbench demo: a small end-to-end run on a generated model: rays, every
// variant at a few θ, both ray kinds, hits checked against brute force, and
// a summary table. The README's first command runs it until the sweep exists.
#include <cmath>
#include <cstdio>
#include <iostream>

#include "core/error.h"
#include "core/hair/generate.h"
#include "harness/agreement.h"
#include "harness/cli.h"
#include "harness/ray_sets.h"
#include "harness/trace_run.h"

namespace hb::cli {

namespace {
/// Agreement of every stride-th hit with the brute-force hits of those rays.
Agreement agreement(const std::vector<Hit>& all, const std::vector<Hit>& truth, size_t stride) {
  std::vector<Hit> sampled;
  for (size_t i = 0; i < all.size(); i += stride) sampled.push_back(all[i]);
  return compare_hits(truth, sampled);
}
}  // namespace

void add_demo(CLI::App& app) {
  struct Args {
    std::string style = "curly";
    unsigned strands = 1500, size = 256, threads = 0, stride = 16;
    std::vector<float> thetas{0.05f, 0.025f, 0.015f};
    uint64_t seed = 1;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "demo", "end-to-end check on a small generated model: every variant, both ray kinds, brute-force agreement");
  sub->add_option("--style", args->style, "wavy, curly or fur")->capture_default_str();
  sub->add_option("--strands", args->strands, "strands to generate")->capture_default_str();
  sub->add_option("--size", args->size, "coherent image is SIZE × SIZE")->capture_default_str();
  sub->add_option("--theta", args->thetas, "θ list for the Bθ variants")->capture_default_str();
  sub->add_option("--check-stride", args->stride, "brute force checks every Nth ray")->capture_default_str();
  add_threads(*sub, args->threads);
  sub->callback([args] {
    with_threads(args->threads, [&] {
      HairModel m = generate_hair(parse_style(args->style), args->strands, args->seed);
      auto curves = std::make_shared<const std::vector<Curve>>(catmull_rom_curves(m));
      std::fprintf(stderr, "model: %s, %zu strands, %zu curves\n", args->style.c_str(), m.strand_count(),
                   curves->size());
      RaySetConfig rc;
      rc.width = rc.height = args->size;
      struct Set {
        RayKind kind;
        std::vector<Ray> rays, sample;
        std::vector<Hit> truth;
      };
      std::vector<Set> sets;
      for (RayKind k : {RayKind::coherent, RayKind::incoherent}) {
        Set s{k, make_rays(*curves, k, rc), {}, {}};
        for (size_t i = 0; i < s.rays.size(); i += args->stride) s.sample.push_back(s.rays[i]);
        s.truth = trace_brute_force(*curves, s.sample, 3).hits;
        std::fprintf(stderr, "%s: %zu rays, brute force on %zu of them\n", ray_kind_name(k), s.rays.size(),
                     s.sample.size());
        sets.push_back(std::move(s));
      }
      std::printf("%-16s %7s %9s %9s %9s %9s %10s %10s\n", "variant", "theta", "prims", "MB", "build_s",
                  "coh_MRPS", "incoh_MRPS", "bf_agree");
      // bf_agree: exact agreement for our variants, hit/miss agreement for Embree.
      bool all_agree = true;
      for (const VariantInfo& info : variant_registry()) {
        std::vector<float> thetas = info.uses_theta ? args->thetas : std::vector<float>{INFINITY};
        for (float theta : thetas) {
          VariantParams p;
          p.theta = theta;
          std::unique_ptr<Variant> v = info.make();
          v->build(curves, p);
          double mrps[2], agree = 1.0;
          for (size_t k = 0; k < sets.size(); ++k) {
            TraceResult r = trace_rays(*v, sets[k].rays, {.warmup = 1, .repetitions = 3});
            mrps[k] = r.mrps();
            Agreement g = agreement(r.hits, sets[k].truth, args->stride);
            // Ours must equal brute force exactly; Embree's ribbons only nearly (hit/miss).
            agree = std::min(agree, info.exact ? g.exact_rate() : g.hit_miss_rate());
          }
          all_agree = all_agree && (agree == 1.0 || !info.exact);
          const BuildReport& b = v->report();
          std::printf("%-16s %7s %9llu %9.2f %9.3f %9.2f %10.2f %10.6f\n", info.name.c_str(),
                      std::isfinite(theta) ? std::to_string(theta).substr(0, 5).c_str() : "-",
                      static_cast<unsigned long long>(b.primitives), double(b.memory.total()) / 1e6,
                      b.build_seconds + b.prim_gen_seconds + b.compress_seconds, mrps[0], mrps[1], agree);
        }
      }
      if (!all_agree) throw Error("some variant disagrees with brute force (bf_agree < 1)");
      std::printf("every variant of ours equals brute force on every checked ray\n");
    });
  });
}

}  // namespace hb::cli

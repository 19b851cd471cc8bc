// Awkward rays, in the manner of Embree's verify tests: degenerate rays
// (NaN, infinite or zero directions, NaN origins, tnear > tfar) hit nothing
// in every variant, and rays that start inside a fibre or graze its
// silhouette give brute force's hits exactly in every variant of ours, a
// failure threshold of zero rays. Embree, which intersects its own ribbons, is
// held to a stated agreement rate on the grazing rays instead.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/hair/generate.h"
#include "core/intersect/brute_force.h"
#include "core/math/random.h"
#include "harness/agreement.h"
#include "tests/test_util.h"
#include "variants/registry.h"

namespace hb {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

struct RayCase {
  const char* name;
  std::vector<Ray> rays;
};

std::shared_ptr<const std::vector<Curve>> model() {
  static auto curves =
      std::make_shared<const std::vector<Curve>>(catmull_rom_curves(generate_hair(HairStyle::curly, 120, 11)));
  return curves;
}

std::vector<RayCase> awkward_rays() {
  const std::vector<Curve>& curves = *model();
  Rng rng(5, 3);
  auto random_dir = [&] {
    Vec3f d{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    return length(d) > 1e-3f ? d : Vec3f{0, 0, 1};
  };
  std::vector<RayCase> cases;
  // Degenerate: must miss.
  Vec3f o = eval(curves[0], 0.5f).xyz() + Vec3f{0, 0, 5};
  cases.push_back({"degenerate",
                   {Ray{o, {kNaN, 0, -1}}, Ray{o, {0, 0, 0}}, Ray{o, {kInf, 0, -1}}, Ray{{kNaN, 0, 0}, {0, 0, -1}},
                    Ray{{kInf, 0, 0}, {0, 0, -1}}, Ray{o, {0, 0, -1}, 10.0f, 1.0f}, Ray{o, {0, 0, -1}, kNaN, kInf},
                    Ray{o, {0, 0, -1}, 0.0f, kNaN}}});
  // Origins on fibres' centre lines (inside the fibre), any direction, tnear 0.
  RayCase inside{"inside a fibre", {}};
  for (int i = 0; i < 3000; ++i) {
    const Curve& c = curves[rng.below(uint32_t(curves.size()))];
    inside.rays.push_back(Ray{eval(c, rng.uniform()).xyz(), random_dir()});
  }
  cases.push_back(inside);
  // Grazing: aimed at a centre-line point, offset across the ray by the
  // radius times 1 ± 1e-3, so the ray passes just inside or just outside the
  // silhouette.
  RayCase grazing{"grazing", {}};
  for (int i = 0; i < 3000; ++i) {
    const Curve& c = curves[rng.below(uint32_t(curves.size()))];
    float u = rng.uniform();
    Vec4f p = eval(c, u);
    Vec3f d = normalize(random_dir());
    Vec3f side = normalize(cross(d, normalize(eval_derivative(c, u).xyz())));
    if (!is_finite(side)) continue;
    float r = p.w * (1.0f + (i % 2 ? 1e-3f : -1e-3f));
    Vec3f target = p.xyz() + side * r;
    grazing.rays.push_back(Ray{target - d * 3.0f, d});
  }
  cases.push_back(grazing);
  // The grazing rays with a degenerate one in every seventh place: rays
  // traced in turn skip those without losing their place.
  RayCase mixed{"grazing and degenerate", grazing.rays};
  const std::vector<Ray>& degenerate = cases.front().rays;
  for (size_t i = 0; i < mixed.rays.size(); i += 7) mixed.rays[i] = degenerate[(i / 7) % degenerate.size()];
  cases.push_back(mixed);
  return cases;
}

TEST(RayRobustness, EveryVariantOfOursMatchesBruteForceOnAwkwardRays) {
  auto curves = model();
  std::vector<RayCase> cases = awkward_rays();
  for (const RayCase& rc : cases) {
    std::vector<Hit> truth(rc.rays.size());
    brute_force_trace(*curves, rc.rays, truth, 3);
    if (std::string(rc.name) == "degenerate") {
      for (const Hit& h : truth) EXPECT_FALSE(h.valid()) << "brute force hit with a degenerate ray";
    }
    size_t hits = 0;
    for (const Hit& h : truth) hits += h.valid();
    if (std::string(rc.name) != "degenerate") {
      EXPECT_GT(hits, rc.rays.size() / 10) << rc.name << ": too few hits to mean anything";
    }
    // (variant, options): Embree also with 8-ray packets, ours also with
    // quantized OBB nodes (whose boxes' margins must hold on these rays too),
    // 4-wide and 8-wide with axis-coded leaf boxes.
    std::vector<std::pair<const VariantInfo*, nlohmann::json>> runs;
    for (const VariantInfo& info : variant_registry()) {
      runs.push_back({&info, nlohmann::json::object()});
      if (!info.exact) runs.push_back({&info, {{"packets", true}}});
      if (std::any_of(info.options.begin(), info.options.end(),
                      [](const VariantOption& o) { return o.key == "obb_node"; })) {
        runs.push_back({&info, {{"obb_node", "quantized"}}});
        runs.push_back({&info, {{"obb_node", "quantized"}, {"width", 8}, {"leaf", "axis-obbs"}}});
      }
      if (info.exact) runs.push_back({&info, {{"rays_in_turn", 3}, {"width", 8}, {"leaf", "axis-obbs"}}});
    }
    for (const auto& [info_ptr, options] : runs) {
      const VariantInfo& info = *info_ptr;
      VariantParams p;
      if (info.uses_theta) p.theta = 0.025f;
      p.options = options;
      std::unique_ptr<Variant> v = info.make();
      v->build(curves, p);
      std::vector<Hit> got(rc.rays.size());
      v->trace(rc.rays, got);
      if (std::string(rc.name) == "degenerate") {
        for (size_t i = 0; i < got.size(); ++i) EXPECT_FALSE(got[i].valid()) << info.name << " hit degenerate ray " << i;
        continue;
      }
      if (std::string(rc.name) == "grazing and degenerate") {
        for (size_t i = 0; i < got.size(); i += 7) EXPECT_FALSE(got[i].valid()) << info.name << " hit degenerate ray " << i;
      }
      if (info.exact) {
        EXPECT_TRUE(test::same_hits(rc.rays, truth, got, 0.0f))
            << info.name << " " << options.dump() << " on " << rc.name << " rays";
      } else if (std::string(rc.name) == "grazing") {
        // Embree's ribbons face the ray, ours are round: at the silhouette
        // they may differ. Threshold: hit/miss agrees on 90% of grazing rays.
        Agreement a = compare_hits(truth, got);
        EXPECT_GE(a.hit_miss_rate(), 0.9) << info.name << " on grazing rays";
      }
    }
  }
}

}  // namespace
}  // namespace hb

namespace hb {
namespace {

// Degenerate but valid geometry is treated one way in every variant: a
// zero-length curve (all control points equal: a strand's repeated points) is
// a ball of its radius, since every piece's closest point is that point; a
// curve of radius 0 is never hit. Every variant of ours gives brute force's
// hits on hair mixed with both.
TEST(DegenerateGeometry, ZeroLengthAndZeroRadiusCurvesEverywhereAlike) {
  std::vector<Curve> curves = test::random_hair(400, 21);
  Rng rng(9, 2);
  for (int i = 0; i < 200; ++i) {
    Vec3f p{rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2)};
    Vec4f c{p, 0.05f};
    curves.push_back(Curve{{c, c, c, c}});  // zero length
    Curve z = curves[size_t(i)];
    for (Vec4f& q : z.cp) q.w = 0.0f;  // zero radius
    curves.push_back(z);
  }
  auto shared = std::make_shared<const std::vector<Curve>>(curves);
  std::vector<Ray> rays = test::random_rays(4000, 23);
  // Rays aimed straight at the balls.
  for (size_t i = 400; i < curves.size(); i += 2) {
    Vec3f target = curves[i].cp[0].xyz();
    rays.push_back(Ray{target + Vec3f{0.01f, 0.02f, 6}, {0, 0, -1}});
  }
  std::vector<Hit> truth(rays.size());
  brute_force_trace(*shared, rays, truth, 3);
  size_t balls = 0, zero_radius = 0;
  for (const Hit& h : truth) {
    if (!h.valid() || h.curve < 400) continue;
    ++((h.curve - 400) % 2 == 0 ? balls : zero_radius);  // curves 400, 402, … are the balls
  }
  EXPECT_GT(balls, 150u) << "the zero-length curves must be hit, as balls";
  EXPECT_EQ(zero_radius, 0u) << "a curve of radius 0 must never be hit";
  for (const VariantInfo& info : variant_registry()) {
    if (!info.exact) continue;
    VariantParams p;
    if (info.uses_theta) p.theta = 0.02f;
    std::unique_ptr<Variant> v = info.make();
    v->build(shared, p);
    std::vector<Hit> got(rays.size());
    v->trace(rays, got);
    EXPECT_TRUE(test::same_hits(rays, truth, got, 0.0f)) << info.name;
  }
}

}  // namespace
}  // namespace hb

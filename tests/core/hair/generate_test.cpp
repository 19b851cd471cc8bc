// Procedural models and densify: determinism, counts, the curvature and
// dispersion orderings the paper's models have, and the calibration of
// segments per curve over the paper's θ lists.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/curve/segment.h"
#include "core/error.h"
#include "core/hair/densify.h"
#include "core/hair/generate.h"
#include "core/math/random.h"

namespace hb {
namespace {

constexpr HairStyle kStyles[] = {HairStyle::wavy, HairStyle::curly, HairStyle::fur};

bool same(const HairModel& a, const HairModel& b) {
  return a.strand_begin == b.strand_begin && a.points.size() == b.points.size() &&
         std::equal(a.points.begin(), a.points.end(), b.points.begin());
}

float median_dmax(const HairModel& m) {
  std::vector<float> d;
  for (const Curve& c : catmull_rom_curves(m)) d.push_back(curvature_dmax(c));
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

/// How aligned the curves are: mean |cos| between each curve's unit dominant
/// direction and the principal axis of all of them (1 = all parallel, 0.5 for
/// uniformly random directions). The axis is the top eigenvector of Σ d dᵀ
/// (power iteration), so opposite directions count as aligned.
float alignment(const HairModel& m) {
  std::vector<Vec3f> dirs;
  for (const Curve& c : catmull_rom_curves(m)) {
    Vec3f d = dominant_direction(c);
    if (length(d) > 0.0f) dirs.push_back(normalize(d));
  }
  double t[3][3] = {};
  for (Vec3f d : dirs)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) t[i][j] += double(d[i]) * double(d[j]);
  double v[3] = {0.3, 0.5, 0.7};
  for (int it = 0; it < 100; ++it) {
    double w[3] = {};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) w[i] += t[i][j] * v[j];
    double n = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    for (int i = 0; i < 3; ++i) v[i] = w[i] / n;
  }
  const Vec3f axis{float(v[0]), float(v[1]), float(v[2])};
  double sum = 0.0;
  for (Vec3f d : dirs) sum += std::abs(dot(d, axis));
  return float(sum / double(dirs.size()));
}

double segments_per_curve(const HairModel& m, float theta) {
  const std::vector<Curve> curves = catmull_rom_curves(m);
  return double(subdivide_curves(curves, theta).size()) / double(curves.size());
}

TEST(Generate, StyleNamesRoundTrip) {
  for (HairStyle s : kStyles) EXPECT_EQ(parse_style(style_name(s)), s) << style_name(s);
  try {
    parse_style("straight");
    ADD_FAILURE() << "parse_style(\"straight\") did not throw";
  } catch (const Error& e) {
    const std::string msg = e.what();
    for (const char* name : {"straight", "wavy", "curly", "fur"})
      EXPECT_NE(msg.find(name), std::string::npos) << "message: " << msg;
  }
}

TEST(Generate, IsDeterministicBySeed) {
  for (HairStyle s : kStyles) {
    EXPECT_TRUE(same(generate_hair(s, 300, 7), generate_hair(s, 300, 7))) << style_name(s);
    EXPECT_FALSE(same(generate_hair(s, 300, 7), generate_hair(s, 300, 8))) << style_name(s);
  }
}

TEST(Generate, StrandCountOption) {
  for (HairStyle s : kStyles) {
    for (unsigned n : {1u, 17u, 250u}) {
      const HairModel m = generate_hair(s, n, 3);
      ASSERT_EQ(m.strand_count(), n) << style_name(s);
      for (size_t k = 0; k < n; ++k) ASSERT_EQ(m.strand_size(k), points_per_strand(s)) << style_name(s);
    }
    // A smaller count is a prefix of a larger one.
    const HairModel small = generate_hair(s, 40, 3), large = generate_hair(s, 80, 3);
    EXPECT_TRUE(std::equal(small.points.begin(), small.points.end(), large.points.begin())) << style_name(s);
  }
  EXPECT_EQ(points_per_strand(HairStyle::wavy), 23u);
  EXPECT_EQ(points_per_strand(HairStyle::fur), 5u);
}

TEST(Generate, DefaultSizesAreThePapers) {
  EXPECT_EQ(default_strands(HairStyle::wavy), 34000u);
  EXPECT_EQ(default_strands(HairStyle::curly), 45000u);
  EXPECT_EQ(default_strands(HairStyle::fur), 250000u);
  for (HairStyle s : kStyles) {
    const HairModel m = generate_hair(s, 0, 1);
    EXPECT_EQ(m.strand_count(), default_strands(s)) << style_name(s);
  }
  EXPECT_EQ(generate_hair(HairStyle::curly, 0, 1).curve_count(), 990000u);  // ~1M, as in Figure 1
  EXPECT_EQ(generate_hair(HairStyle::fur, 0, 1).curve_count(), 1000000u);
}

TEST(Generate, PointsAreFiniteAndStrandsTaper) {
  for (HairStyle s : kStyles) {
    const HairModel m = generate_hair(s, 500, 2);
    for (size_t k = 0; k < m.strand_count(); ++k) {
      const Vec4f root = m.points[m.strand_begin[k]], tip = m.points[m.strand_begin[k + 1] - 1];
      for (uint32_t i = m.strand_begin[k]; i < m.strand_begin[k + 1]; ++i) {
        ASSERT_TRUE(is_finite(m.points[i].xyz())) << style_name(s) << " strand " << k << " point " << i;
        ASSERT_GT(m.points[i].w, 0.0f) << style_name(s) << " strand " << k << " point " << i;
      }
      EXPECT_LT(tip.w, root.w) << style_name(s) << " strand " << k;
      // Human radii are thin compared with the ~0.14 strand spacing.
      EXPECT_LE(root.w, s == HairStyle::fur ? 0.07f : 0.04f) << style_name(s) << " strand " << k;
    }
  }
}

TEST(Generate, HumanHairStaysOutsideTheHead) {
  for (HairStyle s : {HairStyle::wavy, HairStyle::curly}) {
    const HairModel m = generate_hair(s, 2000, 4);
    for (size_t i = 0; i < m.points.size(); ++i)
      ASSERT_GE(length(m.points[i].xyz()), 10.0f * (1.0f - 1e-5f))
          << style_name(s) << " point " << i << " (" << m.points[i].x << ", " << m.points[i].y << ", "
          << m.points[i].z << ") is inside the head sphere";
  }
}

TEST(Generate, CurlyIsMoreCurvedThanWavy) {
  for (uint64_t seed : {1, 2, 3}) {
    const float wavy = median_dmax(generate_hair(HairStyle::wavy, 2000, seed));
    const float curly = median_dmax(generate_hair(HairStyle::curly, 2000, seed));
    EXPECT_GT(curly, 1.5f * wavy) << "seed " << seed << ": median d_max wavy " << wavy << ", curly " << curly;
  }
}

TEST(Generate, FurIsMoreDispersedThanHumanHair) {
  for (uint64_t seed : {1, 2, 3}) {
    const float wavy = alignment(generate_hair(HairStyle::wavy, 2000, seed));
    const float curly = alignment(generate_hair(HairStyle::curly, 2000, seed));
    const float fur = alignment(generate_hair(HairStyle::fur, 10000, seed));
    EXPECT_LT(fur + 0.1f, wavy) << "seed " << seed << ": alignment wavy " << wavy << ", fur " << fur;
    EXPECT_LT(fur, curly) << "seed " << seed << ": alignment curly " << curly << ", fur " << fur;
  }
}

TEST(Generate, SegmentsPerCurveMatchTheCalibration) {
  // The README's table, within bands: Algorithm 1 at the paper's θ lists.
  struct Band {
    HairStyle style;
    float theta;
    double lo, hi;
  };
  const Band bands[] = {
      {HairStyle::wavy, 0.075f, 1.0, 1.2},  {HairStyle::wavy, 0.015f, 1.5, 2.2},
      {HairStyle::curly, 0.075f, 1.25, 2.0}, {HairStyle::curly, 0.015f, 3.2, 3.9},
      {HairStyle::fur, 0.15f, 1.05, 1.5},   {HairStyle::fur, 0.075f, 1.5, 2.5},
  };
  for (const Band& b : bands) {
    const HairModel m = generate_hair(b.style, b.style == HairStyle::fur ? 20000 : 3000, 1);
    const double spc = segments_per_curve(m, b.theta);
    EXPECT_GE(spc, b.lo) << style_name(b.style) << " at θ " << b.theta;
    EXPECT_LE(spc, b.hi) << style_name(b.style) << " at θ " << b.theta;
  }
  // More segments at smaller θ, for every style.
  for (HairStyle s : kStyles) {
    const HairModel m = generate_hair(s, 1000, 1);
    const float big = s == HairStyle::fur ? 0.15f : 0.075f, small = s == HairStyle::fur ? 0.075f : 0.015f;
    EXPECT_LT(segments_per_curve(m, big), segments_per_curve(m, small)) << style_name(s);
  }
}

// densify

TEST(Densify, GuidesFirstThenKFollowersEach) {
  const HairModel guides = generate_hair(HairStyle::wavy, 200, 5);
  for (unsigned k : {0u, 1u, 4u}) {
    DensifyOptions o;
    o.per_guide = k;
    const HairModel d = densify(guides, o);
    ASSERT_EQ(d.strand_count(), guides.strand_count() * (k + 1)) << "k " << k;
    // The guides are strands 0 … G−1, unchanged.
    EXPECT_TRUE(std::equal(guides.points.begin(), guides.points.end(), d.points.begin())) << "k " << k;
    for (size_t g = 0; g < guides.strand_count(); ++g)
      for (unsigned j = 0; j < k; ++j) {
        const size_t f = guides.strand_count() + g * k + j;
        ASSERT_EQ(d.strand_size(f), guides.strand_size(g)) << "follower " << j << " of guide " << g;
        for (size_t i = 0; i < guides.strand_size(g); ++i)
          EXPECT_EQ(d.points[d.strand_begin[f] + i].w, guides.points[guides.strand_begin[g] + i].w)
              << "follower " << j << " of guide " << g << " point " << i << ": radius differs";
      }
  }
}

TEST(Densify, FollowersSitInTheRootDiscAndSpreadTowardsTheTip) {
  const HairModel guides = generate_hair(HairStyle::curly, 100, 6);
  DensifyOptions o;
  o.per_guide = 6;
  o.root_radius = 0.2f;
  o.tip_spread = 2.0f;
  o.seed = 9;
  const HairModel d = densify(guides, o);
  const size_t G = guides.strand_count();
  for (size_t g = 0; g < G; ++g) {
    const Vec4f* p = guides.points.data() + guides.strand_begin[g];
    const size_t n = guides.strand_size(g);
    const Vec3f tangent = normalize(p[1].xyz() - p[0].xyz());
    for (unsigned j = 0; j < o.per_guide; ++j) {
      const Vec4f* q = d.points.data() + d.strand_begin[G + g * o.per_guide + j];
      const Vec3f root_offset = q[0].xyz() - p[0].xyz();
      EXPECT_LE(length(root_offset), o.root_radius * 1.0001f) << "guide " << g << " follower " << j;
      EXPECT_LE(std::abs(dot(root_offset, tangent)), 1e-4f) << "guide " << g << " follower " << j
                                                            << ": root offset not perpendicular to the guide";
      // At the tip the offset is tip_spread × the root's, up to the small jitter.
      const Vec3f tip_offset = q[n - 1].xyz() - p[n - 1].xyz();
      EXPECT_LE(length(tip_offset - root_offset * o.tip_spread), 0.05f * o.root_radius)
          << "guide " << g << " follower " << j;
    }
  }
}

TEST(Densify, DrawsTheJitterInOneOrderWhateverTheCompiler) {
  // A follower point's jitter is three draws of the guide's stream, z first
  // (the order the published models were made in). Drawn as a call's
  // arguments, their order would be the compiler's: clang's differs from
  // GCC's, and the sanitized suite is built with clang.
  HairModel guides;
  const Vec4f strand[3] = {{0, 0, 0, 0.1f}, {0, 1, 0, 0.1f}, {0, 2, 0, 0.1f}};
  guides.add_strand(strand, 3);
  const DensifyOptions o{.per_guide = 1, .root_radius = 1.0f, .tip_spread = 1.0f, .seed = 5};
  const HairModel d = densify(guides, o);
  ASSERT_EQ(d.strand_count(), 2u);
  Rng rng(o.seed, 0);
  for (int k = 0; k < 2; ++k) (void)rng.uniform();  // the root's offset: radius, then angle
  const float jitter = 0.02f * o.root_radius;
  const Vec4f* q = d.points.data() + d.strand_begin[1];
  const Vec3f offset = q[0].xyz() - strand[0].xyz();
  for (int i = 1; i < 3; ++i) {
    const float dz = rng.uniform(-1, 1), dy = rng.uniform(-1, 1), dx = rng.uniform(-1, 1);
    const Vec3f got = (q[i].xyz() - strand[i].xyz() - offset) * (1.0f / jitter);
    EXPECT_NEAR(got.x, dx, 1e-4f) << "point " << i;
    EXPECT_NEAR(got.y, dy, 1e-4f) << "point " << i;
    EXPECT_NEAR(got.z, dz, 1e-4f) << "point " << i;
  }
}

TEST(Densify, IsDeterministicBySeed) {
  const HairModel guides = generate_hair(HairStyle::fur, 300, 1);
  DensifyOptions a;
  a.seed = 3;
  DensifyOptions b = a;
  b.seed = 4;
  EXPECT_TRUE(same(densify(guides, a), densify(guides, a)));
  EXPECT_FALSE(same(densify(guides, a), densify(guides, b)));
}

TEST(Densify, AutomaticRootRadiusFollowsRootSpacing) {
  // Guides on a grid of spacing 2: the mean nearest-root distance is 2, so the
  // automatic radius is 1 and no follower root lies farther than 1 from its guide.
  HairModel guides;
  for (int x = 0; x < 10; ++x)
    for (int z = 0; z < 10; ++z) {
      Vec4f pts[4];
      for (int i = 0; i < 4; ++i) pts[i] = Vec4f(2.0f * x, float(i), 2.0f * z, 0.01f);
      guides.add_strand(pts, 4);
    }
  DensifyOptions o;
  o.per_guide = 20;
  const HairModel d = densify(guides, o);
  float farthest = 0.0f;
  for (size_t g = 0; g < 100; ++g)
    for (unsigned j = 0; j < o.per_guide; ++j) {
      const Vec3f root = d.points[d.strand_begin[100 + g * o.per_guide + j]].xyz();
      const Vec3f off = root - guides.points[4 * g].xyz();
      farthest = std::max(farthest, length(off));
    }
  EXPECT_LE(farthest, 1.0001f);
  EXPECT_GT(farthest, 0.8f) << "2000 uniform points in a unit disc reach near its rim";
  // A single guide falls back to a fraction of the model size: followers still differ.
  HairModel one;
  one.add_strand(guides.points.data(), 4);
  const HairModel d1 = densify(one, o);
  EXPECT_NE(d1.points[4].xyz(), one.points[0].xyz());
}

TEST(Densify, RejectsBadOptions) {
  const HairModel guides = generate_hair(HairStyle::wavy, 10, 1);
  DensifyOptions o;
  o.root_radius = -1.0f;
  EXPECT_THROW(densify(guides, o), Error);
  o.root_radius = 0.0f;
  o.tip_spread = std::nanf("");
  EXPECT_THROW(densify(guides, o), Error);
}

}  // namespace
}  // namespace hb

// Seeded property tests of the curve math, in the manner of pbrt's
// splines_test: many random curves, many parameters, the input printed.
#include <gtest/gtest.h>

#include "core/curve/bezier.h"
#include "core/curve/segment.h"
#include "tests/test_util.h"

namespace hb {
namespace {

float dist(Vec4f a, Vec4f b) { return length(a.xyz() - b.xyz()) + std::abs(a.w - b.w); }

TEST(Bezier, EvaluatesEndpointsAndMatchesBernstein) {
  Rng rng(7);
  for (int i = 0; i < 200; ++i) {
    Curve c = test::random_curve(rng);
    EXPECT_EQ(eval(c, 0.0f), c.cp[0]);
    EXPECT_EQ(eval(c, 1.0f), c.cp[3]);
    // Midpoint by the closed form (c0 + 3c1 + 3c2 + c3) / 8.
    Vec4f mid = (c.cp[0] + c.cp[1] * 3.0f + c.cp[2] * 3.0f + c.cp[3]) * 0.125f;
    EXPECT_LT(dist(eval(c, 0.5f), mid), 1e-5f) << "curve " << i;
  }
}

TEST(Bezier, SplitHalvesTraceTheSameCurve) {
  Rng rng(11);
  for (int i = 0; i < 200; ++i) {
    Curve c = test::random_curve(rng);
    float u = rng.uniform(0.05f, 0.95f);
    auto [left, right] = split(c, u);
    for (int k = 0; k <= 16; ++k) {
      float s = float(k) / 16.0f;
      EXPECT_LT(dist(eval(left, s), eval(c, s * u)), 1e-5f) << "curve " << i << " u " << u << " s " << s;
      EXPECT_LT(dist(eval(right, s), eval(c, u + s * (1 - u))), 1e-5f) << "curve " << i << " u " << u;
    }
    Curve sub = subcurve(c, 0.25f, 0.5f);
    for (int k = 0; k <= 8; ++k) {
      float s = float(k) / 8.0f;
      EXPECT_LT(dist(eval(sub, s), eval(c, 0.25f + 0.25f * s)), 1e-5f) << "curve " << i;
    }
  }
}

TEST(Bezier, BoundsHoldEveryPointWithItsRadius) {
  Rng rng(13);
  for (int i = 0; i < 200; ++i) {
    Curve c = test::random_curve(rng);
    Box3f b = bounds(c);
    Frame f = Frame::from_z(test::random_vec(rng, -1, 1));
    Box3f bf = bounds_in(c, f);
    for (int k = 0; k <= 64; ++k) {
      Vec4f p = eval(c, rng.uniform());
      Box3f ball{p.xyz() - Vec3f(p.w * 0.999f), p.xyz() + Vec3f(p.w * 0.999f)};
      EXPECT_TRUE(b.contains(ball)) << "curve " << i;
      Vec3f q = f.to_local(p.xyz());
      EXPECT_TRUE(bf.contains(Box3f{q - Vec3f(p.w * 0.999f), q + Vec3f(p.w * 0.999f)})) << "curve " << i;
    }
  }
}

TEST(Bezier, CurvatureOfAStraightCurveIsZeroAndOfABentOneIsTheOffset) {
  Curve straight{{Vec4f(0, 0, 0, 1), Vec4f(1, 0, 0, 1), Vec4f(2, 0, 0, 1), Vec4f(3, 0, 0, 1)}};
  EXPECT_FLOAT_EQ(curvature_dmax(straight), 0.0f);
  Curve bent{{Vec4f(0, 0, 0, 1), Vec4f(1, 0.5f, 0, 1), Vec4f(2, -2, 0, 1), Vec4f(3, 0, 0, 1)}};
  EXPECT_FLOAT_EQ(curvature_dmax(bent), 2.0f);
}

TEST(Subdivision, RespectsTheLevelCapAndGrowsAsThetaShrinks) {
  std::vector<Curve> curves = test::random_hair(500, 3);
  size_t previous = 0;
  for (float theta : {1.0f, 0.1f, 0.05f, 0.02f, 0.01f, 0.001f, 0.0f}) {
    std::vector<SegmentRef> refs = subdivide_curves(curves, theta);
    EXPECT_GE(refs.size(), previous) << "theta " << theta;
    EXPECT_LE(refs.size(), curves.size() << kMaxSubdivisionLevel);
    previous = refs.size();
    for (SegmentRef r : refs) EXPECT_LE(r.level(), unsigned(kMaxSubdivisionLevel));
  }
  EXPECT_EQ(previous, curves.size() << kMaxSubdivisionLevel) << "θ = 0 splits everything to 2^n";
  std::vector<SegmentRef> b = subdivide_curves(curves, INFINITY);
  ASSERT_EQ(b.size(), curves.size());
  for (size_t i = 0; i < b.size(); ++i) EXPECT_EQ(b[i], SegmentRef::make(i, 0, 0));
}

TEST(Subdivision, SegmentsBelowThresholdAreFlatEnough) {
  std::vector<Curve> curves = test::random_hair(300, 5);
  const float theta = 0.02f;
  for (SegmentRef r : subdivide_curves(curves, theta)) {
    if (r.level() == kMaxSubdivisionLevel) continue;
    EXPECT_LE(curvature_dmax(segment_curve(curves[r.curve()], r)), theta * 1.0001f) << "curve " << r.curve();
  }
}

TEST(SegmentRef, RoundTripsEveryField) {
  Rng rng(17);
  for (int i = 0; i < 1000; ++i) {
    uint64_t curve = (uint64_t(rng.next_u32()) << 27) ^ rng.next_u32();
    unsigned level = rng.below(4), offset = rng.below(1u << level);
    SegmentRef r = SegmentRef::make(curve, level, offset);
    EXPECT_EQ(r.curve(), curve);
    EXPECT_EQ(r.level(), level);
    EXPECT_EQ(r.offset(), offset);
    EXPECT_FLOAT_EQ(r.u0(), float(offset) / float(1u << level));
    EXPECT_FLOAT_EQ(r.u1() - r.u0(), 1.0f / float(1u << level));
  }
}

}  // namespace
}  // namespace hb

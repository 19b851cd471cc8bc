// The reference ray–curve test: analytic cases, and the property that makes
// B and Bθ variants agree: segments test exactly the pieces of their curve.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>

#include "core/intersect/brute_force.h"
#include "core/intersect/line_pieces.h"
#include "core/intersect/line_pieces_simd.h"
#include "tests/test_util.h"

namespace hb {
namespace {

Curve straight_x(float r) {
  return Curve{{Vec4f(-1, 0, 0, r), Vec4f(-1.0f / 3, 0, 0, r), Vec4f(1.0f / 3, 0, 0, r), Vec4f(1, 0, 0, r)}};
}

Hit shoot(const Curve& c, Vec3f org, Vec3f dir, float tnear = 0.0f) {
  Ray ray{org, dir, tnear};
  Hit h;
  intersect_curve(RayPrecomp(ray), c, 0, 3, h);
  return h;
}

TEST(LinePieces, HitsAStraightCurveAtTheAnalyticDistance) {
  const float r = 0.1f;
  Curve c = straight_x(r);
  for (float x : {-0.9f, -0.3f, 0.0f, 0.4f, 0.99f}) {
    for (float y : {0.0f, 0.05f, -0.099f}) {
      Hit h = shoot(c, {x, y, 5}, {0, 0, -1});
      ASSERT_TRUE(h.valid()) << "x " << x << " y " << y;
      EXPECT_FLOAT_EQ(h.t, 5.0f) << "t is the depth of the centre line";
      EXPECT_NEAR(h.u, (x + 1) / 2, 1e-5f);
    }
  }
  // Direction not normalised: t scales inversely.
  Hit h = shoot(c, {0, 0, 5}, {0, 0, -2});
  ASSERT_TRUE(h.valid());
  EXPECT_FLOAT_EQ(h.t, 2.5f);
  // Oblique ray through the centre line at (0.5, 0, 0).
  Vec3f org{0.5f - 3, 0, 4};
  h = shoot(c, org, normalize(Vec3f{0.5f, 0, 0} - org));
  ASSERT_TRUE(h.valid());
  EXPECT_NEAR(h.t, 5.0f, 1e-5f);
}

TEST(LinePieces, MissesJustBeyondTheRadiusAndOutsideTheRayInterval) {
  const float r = 0.1f;
  Curve c = straight_x(r);
  EXPECT_TRUE(shoot(c, {0.2f, r * 0.999f, 5}, {0, 0, -1}).valid());
  EXPECT_FALSE(shoot(c, {0.2f, r * 1.001f, 5}, {0, 0, -1}).valid());
  EXPECT_FALSE(shoot(c, {0.2f, -r * 1.001f, 5}, {0, 0, -1}).valid());
  EXPECT_FALSE(shoot(c, {1.0f + r * 1.01f, 0, 5}, {0, 0, -1}).valid()) << "beyond the end point";
  EXPECT_FALSE(shoot(c, {0.2f, 0, 5}, {0, 0, 1}).valid()) << "behind the origin";
  EXPECT_FALSE(shoot(c, {0.2f, 0, 5}, {0, 0, -1}, 5.5f).valid()) << "before tnear";
}

TEST(LinePieces, InterpolatesTheRadiusAlongAPiece) {
  // Radius 0 at x = -1 growing to 0.2 at x = 1: 0.1 at the middle.
  Curve c = straight_x(0);
  for (int k = 0; k < 4; ++k) c.cp[k].w = 0.2f * float(k) / 3.0f;
  EXPECT_TRUE(shoot(c, {0, 0.099f, 5}, {0, 0, -1}).valid());
  EXPECT_FALSE(shoot(c, {0, 0.101f, 5}, {0, 0, -1}).valid());
}

TEST(LinePieces, SegmentsTestExactlyThePiecesOfTheWholeCurve) {
  Rng rng(23);
  std::vector<Ray> rays = test::random_rays(400, 29, 2.0f);
  for (int i = 0; i < 100; ++i) {
    Curve c = test::random_curve(rng);
    for (unsigned L : {3u, 4u}) {
      for (const Ray& ray : rays) {
        RayPrecomp r(ray);
        Hit whole;
        unsigned pieces = intersect_curve(r, c, 7, L, whole);
        EXPECT_EQ(pieces, 1u << L);
        for (unsigned s = 1; s <= 3; ++s) {
          Hit parts;
          unsigned total = 0;
          for (unsigned d = 0; d < (1u << s); ++d) total += intersect_segment(r, c, SegmentRef::make(7, s, d), L, parts);
          EXPECT_EQ(total, 1u << L);
          // Bit for bit: same t, same u, same curve.
          EXPECT_EQ(whole.curve, parts.curve);
          EXPECT_EQ(std::bit_cast<uint32_t>(whole.t), std::bit_cast<uint32_t>(parts.t)) << "curve " << i << " s " << s;
          EXPECT_EQ(std::bit_cast<uint32_t>(whole.u), std::bit_cast<uint32_t>(parts.u));
        }
      }
    }
  }
}

TEST(LinePieces, SseRaySpaceTransformEqualsTheScalarOneBitForBit) {
  Rng rng(5);
  for (int trial = 0; trial < 2000; ++trial) {
    Curve c = test::random_curve(rng);
    Ray ray{test::random_vec(rng, -5, 5), test::random_vec(rng, -1, 1)};
    RayPrecomp r(ray);
    RayCurve a = to_ray_space(r, c), b = to_ray_space_scalar(r, c);
    for (int i = 0; i < 4; ++i) {
      ASSERT_EQ(std::bit_cast<uint32_t>(a.x[i]), std::bit_cast<uint32_t>(b.x[i])) << trial;
      ASSERT_EQ(std::bit_cast<uint32_t>(a.y[i]), std::bit_cast<uint32_t>(b.y[i])) << trial;
      ASSERT_EQ(std::bit_cast<uint32_t>(a.z[i]), std::bit_cast<uint32_t>(b.z[i])) << trial;
      ASSERT_EQ(std::bit_cast<uint32_t>(a.w[i]), std::bit_cast<uint32_t>(b.w[i])) << trial;
    }
  }
}

/// Both piece tests of one segment from the same incoming hit, compared bit for bit.
void expect_same_piece_hits(const RayPrecomp& r, const Curve& c, SegmentRef seg, unsigned L, Hit in,
                            const char* what) {
  Hit scalar = in, simd = in;
  EXPECT_EQ(intersect_segment(r, c, seg, L, scalar), intersect_segment_simd(r, c, seg, L, simd)) << what;
  EXPECT_EQ(scalar.curve, simd.curve) << what;
  EXPECT_EQ(std::bit_cast<uint32_t>(scalar.t), std::bit_cast<uint32_t>(simd.t)) << what;
  EXPECT_EQ(std::bit_cast<uint32_t>(scalar.u), std::bit_cast<uint32_t>(simd.u)) << what;
}

TEST(LinePieces, SimdKeepsTheScalarHitBitForBit) {
  // Every level and piece count (1 to 32 pieces, up to four 8-lane steps), from no hit, from
  // a hit nearer or farther, and from a tie at the same t with a lower or a higher curve.
  Rng rng(31);
  const std::vector<Ray> rays = test::random_rays(200, 37, 2.0f);
  for (int i = 0; i < 40; ++i) {
    const Curve c = test::random_curve(rng);
    for (unsigned L = 3; L <= kMaxPieceLevel; ++L)
      for (const Ray& ray : rays) {
        const RayPrecomp r(ray);
        for (unsigned s = 0; s <= 3; ++s)
          for (unsigned d = 0; d < (1u << s); ++d) {
            const SegmentRef seg = SegmentRef::make(7, s, d);
            Hit first;
            intersect_segment(r, c, seg, L, first);
            expect_same_piece_hits(r, c, seg, L, Hit{}, "no hit before");
            if (!first.valid()) continue;
            expect_same_piece_hits(r, c, seg, L, Hit{first.t * 0.5f, 3, 0.5f}, "a nearer hit");
            expect_same_piece_hits(r, c, seg, L, Hit{std::nextafter(first.t, 1e30f), 9, 0.5f}, "a farther hit");
            expect_same_piece_hits(r, c, seg, L, Hit{first.t, 3, 0.5f}, "a tie, lower curve");
            expect_same_piece_hits(r, c, seg, L, Hit{first.t, 9, 0.5f}, "a tie, higher curve");
          }
      }
  }
}

TEST(LinePieces, SimdKeepsTheFirstOfPiecesAtTheSameDistance) {
  // A thick straight curve across the ray at constant depth: every piece the ray passes
  // within the radius hits at the same t, and the first of them (the smallest u) is kept.
  const Curve c = straight_x(0.6f);
  const RayPrecomp r(Ray{{0.05f, 0, 5}, {0, 0, -1}});
  for (unsigned L = 3; L <= kMaxPieceLevel; ++L) {
    Hit scalar;
    intersect_curve(r, c, 0, L, scalar);
    ASSERT_TRUE(scalar.valid());
    EXPECT_FLOAT_EQ(scalar.t, 5.0f);
    EXPECT_LT(scalar.u, 0.5f) << "the first piece within the radius, left of the ray";
    expect_same_piece_hits(r, c, SegmentRef::make(0, 0, 0), L, Hit{}, "a thick curve across the ray");
  }
}

TEST(LinePieces, SimdKeepsTheFirstPieceOfABall) {
  // A curve of zero length: all 32 pieces at L = 5 (four 8-lane steps) hit at the same t, and
  // the first piece's (u = 0) is kept.
  const Curve ball{{Vec4f(0, 0, 0, 0.3f), Vec4f(0, 0, 0, 0.3f), Vec4f(0, 0, 0, 0.3f), Vec4f(0, 0, 0, 0.3f)}};
  const RayPrecomp r(Ray{{0.1f, 0, 5}, {0, 0, -1}});
  Hit scalar;
  intersect_segment(r, ball, SegmentRef::make(0, 0, 0), 5, scalar);
  ASSERT_TRUE(scalar.valid());
  EXPECT_EQ(scalar.u, 0.0f);
  expect_same_piece_hits(r, ball, SegmentRef::make(0, 0, 0), 5, Hit{}, "a ball");
}

TEST(BruteForce, ClosestHitWinsAndTiesGoToTheLowerIndex) {
  // Two parallel curves at depth 0 and 1, and a copy of the nearer one.
  Curve near = straight_x(0.1f), far = straight_x(0.1f);
  for (Vec4f& p : far.cp) p.z = -1;
  std::vector<Curve> curves{far, near, near};
  Hit h = brute_force_hit(curves, Ray{{0, 0, 5}, {0, 0, -1}}, 3);
  EXPECT_EQ(h.curve, 1u);
  EXPECT_FLOAT_EQ(h.t, 5.0f);
  h = brute_force_hit(curves, Ray{{0, 0, -5}, {0, 0, 1}}, 3);
  EXPECT_EQ(h.curve, 0u);
  EXPECT_FLOAT_EQ(h.t, 4.0f);
}

}  // namespace
}  // namespace hb

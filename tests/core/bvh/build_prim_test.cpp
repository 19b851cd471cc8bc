// A segment's bounds in a frame, as the builder takes them from its curve:
// the SSE path equals the scalar definition bit for bit, and the box holds
// the segment itself.
#include <gtest/gtest.h>

#include <bit>

#include "core/bvh/build_prim.h"
#include "tests/test_util.h"

namespace hb {
namespace {

SegmentRef random_segment(Rng& rng, uint64_t curve) {
  unsigned level = rng.below(kMaxSubdivisionLevel + 1);
  return SegmentRef::make(curve, level, rng.below(1u << level));
}

TEST(BuildPrim, SegmentBoundsInAFrameEqualTheScalarDefinitionBitForBit) {
  Rng rng(3);
  auto same = [](float a, float b) { return std::bit_cast<uint32_t>(a) == std::bit_cast<uint32_t>(b); };
  for (int trial = 0; trial < 5000; ++trial) {
    Curve c = test::random_curve(rng);
    if (trial % 7 == 0) c.cp[2] = c.cp[1] = c.cp[0];  // repeated points, zero coordinates
    if (trial % 11 == 0) c.cp[0].x = c.cp[3].x = 0.0f;
    SegmentRef r = random_segment(rng, 0);
    Frame f = trial % 5 == 0 ? Frame{} : Frame::from_z(test::random_vec(rng, -1, 1));
    Box3f a = segment_bounds_in(c, r, f), b = segment_bounds_in_scalar(c, r, f);
    for (int k = 0; k < 3; ++k) {
      ASSERT_TRUE(same(a.lower[k], b.lower[k])) << trial << " lower " << k << ": " << a.lower[k] << " vs " << b.lower[k];
      ASSERT_TRUE(same(a.upper[k], b.upper[k])) << trial << " upper " << k << ": " << a.upper[k] << " vs " << b.upper[k];
    }
  }
}

TEST(BuildPrim, SegmentBoundsInAFrameHoldTheSegment) {
  // Points of the segment with their radius, evaluated in double from the
  // curve itself and taken into the frame, lie in the box; and the box is not
  // much larger than the segment's own de Casteljau control points give.
  Rng rng(5);
  for (int trial = 0; trial < 2000; ++trial) {
    Curve c = test::random_curve(rng);
    SegmentRef r = random_segment(rng, 0);
    Frame f = trial % 4 == 0 ? Frame{} : Frame::from_z(test::random_vec(rng, -1, 1));
    Box3f b = segment_bounds_in(c, r, f);
    for (int k = 0; k <= 32; ++k) {
      double u = r.u0() + (r.u1() - r.u0()) * k / 32.0, v = 1 - u;
      double w[4] = {v * v * v, 3 * u * v * v, 3 * u * u * v, u * u * u};
      double p[4] = {0, 0, 0, 0};
      for (int j = 0; j < 4; ++j) {
        p[0] += w[j] * c.cp[j].x, p[1] += w[j] * c.cp[j].y, p[2] += w[j] * c.cp[j].z, p[3] += w[j] * c.cp[j].w;
      }
      const Vec3f* axes[3] = {&f.vx, &f.vy, &f.vz};
      for (int a = 0; a < 3; ++a) {
        double q = double(axes[a]->x) * p[0] + double(axes[a]->y) * p[1] + double(axes[a]->z) * p[2];
        ASSERT_GE(q - p[3], double(b.lower[a])) << "trial " << trial << " axis " << a << " u " << u;
        ASSERT_LE(q + p[3], double(b.upper[a])) << "trial " << trial << " axis " << a << " u " << u;
      }
    }
    Box3f own = pad_bounds(bounds_in(segment_curve(c, r), f));
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(b.lower[a], own.lower[a], 1e-5f) << trial;
      EXPECT_NEAR(b.upper[a], own.upper[a], 1e-5f) << trial;
    }
  }
}

}  // namespace
}  // namespace hb

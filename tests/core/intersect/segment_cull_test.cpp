// The hull cull before the piece test: its matrices give each segment's own
// control points, and it never drops a segment the pieces would hit.
#include <gtest/gtest.h>

#include <limits>

#include "core/intersect/segment_cull.h"
#include "tests/test_util.h"

namespace hb {
namespace {

TEST(SegmentCull, HullWeightsGiveTheSegmentsOwnControlPoints) {
  // The sub-curve built from the weights, evaluated at v, is the curve at
  // u0 + v (u1 − u0).
  Rng rng(7);
  Curve c = test::random_curve(rng);
  for (unsigned s = 0; s <= unsigned(kMaxSubdivisionLevel); ++s)
    for (unsigned d = 0; d < (1u << s); ++d) {
      const auto& m = kSegmentWeights.m[(1u << s) - 1 + d];
      Curve sub;
      for (int i = 0; i < 4; ++i) sub.cp[i] = c.cp[0] * m[0][i] + c.cp[1] * m[1][i] + c.cp[2] * m[2][i] + c.cp[3] * m[3][i];
      for (float v : {0.0f, 0.3f, 0.5f, 1.0f}) {
        float u = (float(d) + v) / float(1u << s);
        Vec4f a = eval(sub, v), b = eval(c, u);
        EXPECT_NEAR(a.x, b.x, 1e-5f) << "s " << s << " δ " << d << " v " << v;
        EXPECT_NEAR(a.y, b.y, 1e-5f);
        EXPECT_NEAR(a.z, b.z, 1e-5f);
        EXPECT_NEAR(a.w, b.w, 1e-5f);
      }
    }
}

TEST(SegmentCull, NeverDropsASegmentThePiecesHitAndDropsMostMisses) {
  Rng rng(11);
  size_t hits = 0, culled = 0, misses = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    Curve c = test::random_curve(rng);
    // Rays aimed near the curve, so that many graze it.
    Vec3f target = eval(c, rng.uniform(0, 1)).xyz() + test::random_vec(rng, -0.08f, 0.08f);
    Vec3f org = test::random_vec(rng, -4, 4);
    Ray ray{org, target - org, trial % 3 == 0 ? rng.uniform(0.0f, 1.0f) : 0.0f,
            trial % 5 == 0 ? rng.uniform(0.5f, 1.5f) : std::numeric_limits<float>::infinity()};
    RayPrecomp r(ray);
    RayCurve rc = to_ray_space(r, c);
    for (unsigned s = 0; s <= unsigned(kMaxSubdivisionLevel); ++s)
      for (unsigned d = 0; d < (1u << s); ++d) {
        SegmentRef seg = SegmentRef::make(0, s, d);
        Hit h;
        intersect_segment(r, rc, seg, 3, h);
        bool may = segment_may_hit(r, rc, seg, ray.tfar);
        if (h.valid()) {
          ++hits;
          ASSERT_TRUE(may) << "culled a hit: trial " << trial << " s " << s << " δ " << d;
          // A closer hit found before: culled only if this one lies beyond it.
          ASSERT_TRUE(segment_may_hit(r, rc, seg, h.t)) << "culled at its own distance";
        } else {
          ++misses;
          culled += !may;
        }
      }
  }
  EXPECT_GT(hits, 1000u);
  EXPECT_GT(culled, misses / 2) << "the cull should drop most misses of rays aimed near the curve";
}


TEST(SegmentCull, SseDecidesAsTheScalarDefinition) {
  // Rays aimed at, near and past random curves, with tfar cutting through
  // them, so that both answers and the boundary between them occur.
  Rng rng(13);
  size_t kept = 0, culled = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    Curve c = test::random_curve(rng);
    Vec3f target = eval(c, rng.uniform(0, 1)).xyz() + test::random_vec(rng, -0.3f, 0.3f);
    Vec3f org = test::random_vec(rng, -4, 4);
    RayPrecomp r(Ray{org, target - org, trial % 3 == 0 ? rng.uniform(0.0f, 1.0f) : 0.0f,
                     std::numeric_limits<float>::infinity()});
    RayCurve rc = to_ray_space(r, c);
    const float tfar = trial % 2 ? rng.uniform(0.5f, 1.5f) : std::numeric_limits<float>::infinity();
    for (unsigned s = 0; s <= unsigned(kMaxSubdivisionLevel); ++s)
      for (unsigned d = 0; d < (1u << s); ++d) {
        SegmentRef seg = SegmentRef::make(0, s, d);
        const bool may = segment_may_hit_scalar(r, rc, seg, tfar);
        ASSERT_EQ(segment_may_hit(r, rc, seg, tfar), may) << "trial " << trial << " s " << s << " δ " << d;
        (may ? kept : culled) += 1;
      }
  }
  EXPECT_GT(kept, 10000u);
  EXPECT_GT(culled, 10000u);
}

}  // namespace
}  // namespace hb

// A conservative cull before the line-piece test: a Bézier segment lies in the
// convex hull of its own control points, and every piece end point, every
// point between them and every interpolated radius with it. So when the
// ray-space bounding box of the segment's control points, widened by the
// largest radius, leaves out the ray (the z axis), or its depth range lies
// outside [tnear, tfar], no piece can be hit and the test is skipped.
//
// The segment's control points across the ray come from the curve's by a
// constant matrix per (level, offset) (blossoming); depth and radius use the
// whole curve's range, which contains the segment's. The cull keeps a margin of 1e-5 of the
// coordinates' magnitude, a hundred times the rounding of the piece test, so
// it never drops a hit the pieces would find: traversal with the cull returns
// brute force's hits bit for bit (tests/variants checks it on every scene).
// It changes the work, not the result; `piece_tests` counts the pieces that
// are still tested.
#pragma once

#include <algorithm>
#include <cmath>

#include "core/curve/segment.h"
#include "core/intersect/line_pieces.h"

#if defined(__SSE4_1__)
#include <immintrin.h>
#endif

namespace hb {

/// Control points of segment (s, δ) of a cubic as weights of the curve's:
/// Q_i = Σ_j m[j][i] P_j, for u ∈ [δ/2^s, (δ+1)/2^s]. Indexed by 2^s − 1 + δ.
struct SegmentHullWeights {
  static constexpr unsigned kCount = (2u << kMaxSubdivisionLevel) - 1;
  alignas(16) float m[kCount][4][4]{};
  constexpr SegmentHullWeights() {
    for (unsigned s = 0; s <= unsigned(kMaxSubdivisionLevel); ++s)
      for (unsigned d = 0; d < (1u << s); ++d) {
        const double u0 = double(d) / double(1u << s), u1 = double(d + 1) / double(1u << s);
        for (unsigned i = 0; i < 4; ++i) {
          // Blossom b(t1, t2, t3) with 3 − i copies of u0 and i of u1, by de
          // Casteljau on the basis: w[j] is P_j's weight.
          const double t[3] = {i > 0 ? u1 : u0, i > 1 ? u1 : u0, i > 2 ? u1 : u0};
          double w[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};  // w[k][j]
          for (unsigned level = 0; level < 3; ++level)
            for (unsigned k = 0; k + level < 3; ++k)
              for (unsigned j = 0; j < 4; ++j) w[k][j] = (1 - t[level]) * w[k][j] + t[level] * w[k + 1][j];
          for (unsigned j = 0; j < 4; ++j) m[(1u << s) - 1 + d][j][i] = float(w[0][j]);
        }
      }
  }
};
inline constexpr SegmentHullWeights kSegmentHullWeights{};

/// Whether segment `seg` of the curve `rc` (in ray space) may be hit closer
/// than tfar. False only when no piece can be.
[[gnu::always_inline]] inline bool segment_may_hit(const RayPrecomp& r, const RayCurve& rc, SegmentRef seg, float tfar) {
  constexpr float kMargin = 1e-5f;
#if defined(__SSE4_1__)
  __m128 x = _mm_load_ps(rc.x), y = _mm_load_ps(rc.y), z = _mm_load_ps(rc.z), w = _mm_load_ps(rc.w);
  if (seg.level() != 0) {
    const auto& m = kSegmentHullWeights.m[(1u << seg.level()) - 1 + seg.offset()];
    auto apply = [&](__m128 p) {
      __m128 q = _mm_mul_ps(_mm_load_ps(m[0]), _mm_shuffle_ps(p, p, 0x00));
      q = _mm_add_ps(q, _mm_mul_ps(_mm_load_ps(m[1]), _mm_shuffle_ps(p, p, 0x55)));
      q = _mm_add_ps(q, _mm_mul_ps(_mm_load_ps(m[2]), _mm_shuffle_ps(p, p, 0xaa)));
      return _mm_add_ps(q, _mm_mul_ps(_mm_load_ps(m[3]), _mm_shuffle_ps(p, p, 0xff)));
    };
    // Across the ray only: depth and radius keep the whole curve's range,
    // which holds the segment's (its control points are convex combinations).
    x = apply(x), y = apply(y);
  }
  // Lanes become (x, y, z, w) of each control point; min and max over them.
  _MM_TRANSPOSE4_PS(x, y, z, w);
  const __m128 lo = _mm_min_ps(_mm_min_ps(x, y), _mm_min_ps(z, w));
  const __m128 hi = _mm_max_ps(_mm_max_ps(x, y), _mm_max_ps(z, w));
  const __m128 abs_mask = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
  const __m128 mag = _mm_max_ps(_mm_and_ps(lo, abs_mask), _mm_and_ps(hi, abs_mask));  // |x|, |y|, |z|, |w|
  alignas(16) float l[4], h[4], a[4];
  _mm_store_ps(l, lo);
  _mm_store_ps(h, hi);
  _mm_store_ps(a, mag);
#else
  RayCurve q = rc;
  if (seg.level() != 0) {
    const auto& m = kSegmentHullWeights.m[(1u << seg.level()) - 1 + seg.offset()];
    for (int i = 0; i < 4; ++i) {
      q.x[i] = m[0][i] * rc.x[0] + m[1][i] * rc.x[1] + m[2][i] * rc.x[2] + m[3][i] * rc.x[3];
      q.y[i] = m[0][i] * rc.y[0] + m[1][i] * rc.y[1] + m[2][i] * rc.y[2] + m[3][i] * rc.y[3];
    }
  }
  float l[4], h[4], a[4];
  auto range = [&](const float* v, int k) {
    l[k] = std::min({v[0], v[1], v[2], v[3]});
    h[k] = std::max({v[0], v[1], v[2], v[3]});
    a[k] = std::max(std::abs(l[k]), std::abs(h[k]));
  };
  range(q.x, 0), range(q.y, 1), range(q.z, 2), range(q.w, 3);
#endif
  // The margin follows the magnitudes the piece test rounds at: the curve's
  // coordinates across the ray, and its depth.
  const float ext = h[3] + kMargin * (std::max(a[0], a[1]) + a[3]);
  if (l[0] > ext || h[0] < -ext || l[1] > ext || h[1] < -ext) return false;
  const float zm = kMargin * a[2];
  return (h[2] + zm) * r.inv_dir_len >= r.ray.tnear && (l[2] - zm) * r.inv_dir_len <= tfar;
}

}  // namespace hb

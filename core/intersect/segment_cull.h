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

#include "core/curve/curve_lanes.h"
#include "core/curve/segment.h"
#include "core/intersect/line_pieces.h"

#if defined(__SSE4_1__)
#include <immintrin.h>
#endif

namespace hb {

inline constexpr float kCullMargin = 1e-5f;

namespace detail {
/// Whether the depth range [lz, hz] (magnitude az), widened by the margin,
/// meets [tnear, tfar] along the ray.
[[gnu::always_inline]] inline bool depth_may_hit(const RayPrecomp& r, float lz, float hz, float az, float tfar) {
  const float zm = kCullMargin * az;
  return (hz + zm) * r.inv_dir_len >= r.ray.tnear && (lz - zm) * r.inv_dir_len <= tfar;
}

/// The cull's decision from the ranges of x, y, z and w over the control
/// points (lo l, hi h, magnitude a). The margin follows the magnitudes the
/// piece test rounds at: the curve's coordinates across the ray, and its depth.
inline bool cull_ranges(const RayPrecomp& r, const float* l, const float* h, const float* a, float tfar) {
  const float ext = h[3] + kCullMargin * (std::max(a[1], a[0]) + a[3]);
  if (l[0] > ext || h[0] < -ext || l[1] > ext || h[1] < -ext) return false;
  return depth_may_hit(r, l[2], h[2], a[2], tfar);
}
}  // namespace detail

/// Whether segment `seg` of the curve `rc` (in ray space) may be hit closer
/// than tfar. False only when no piece can be. The reference definition;
/// segment_may_hit decides the same with SSE.
inline bool segment_may_hit_scalar(const RayPrecomp& r, const RayCurve& rc, SegmentRef seg, float tfar) {
  RayCurve q = rc;
  if (seg.level() != 0) {
    // Across the ray only: depth and radius keep the whole curve's range,
    // which holds the segment's (its control points are convex combinations).
    const auto& m = segment_weights(seg);
    for (int i = 0; i < 4; ++i) {
      q.x[i] = ((m[0][i] * rc.x[0] + m[1][i] * rc.x[1]) + m[2][i] * rc.x[2]) + m[3][i] * rc.x[3];
      q.y[i] = ((m[0][i] * rc.y[0] + m[1][i] * rc.y[1]) + m[2][i] * rc.y[2]) + m[3][i] * rc.y[3];
    }
  }
  float l[4], h[4], a[4];
  // In the order of the SSE min/max tree over the pairs (0, 1) and (2, 3).
  auto range = [&](const float* v, int k) {
    l[k] = std::min(std::min(v[3], v[2]), std::min(v[1], v[0]));
    h[k] = std::max(std::max(v[3], v[2]), std::max(v[1], v[0]));
    a[k] = std::max(std::abs(h[k]), std::abs(l[k]));
  };
  range(q.x, 0), range(q.y, 1), range(q.z, 2), range(q.w, 3);
  return detail::cull_ranges(r, l, h, a, tfar);
}

/// segment_may_hit_scalar with the four control points in SSE lanes: the
/// same operations per value, so the same decision (tests/core checks it).
[[gnu::always_inline]] inline bool segment_may_hit(const RayPrecomp& r, const RayCurve& rc, SegmentRef seg,
                                                   float tfar) {
#if defined(__SSE4_1__)
  __m128 x = _mm_load_ps(rc.x), y = _mm_load_ps(rc.y), z = _mm_load_ps(rc.z), w = _mm_load_ps(rc.w);
  if (seg.level() != 0) {
    const auto& m = segment_weights(seg);
    x = blend_lanes(x, m), y = blend_lanes(y, m);
  }
  // Lanes become (x, y, z, w) of each control point; min and max over them.
  // std::min(a, b) is _mm_min_ps(b, a), likewise max; cull_ranges follows.
  _MM_TRANSPOSE4_PS(x, y, z, w);
  const __m128 lo = _mm_min_ps(_mm_min_ps(x, y), _mm_min_ps(z, w));
  const __m128 hi = _mm_max_ps(_mm_max_ps(x, y), _mm_max_ps(z, w));
  const __m128 abs_mask = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
  const __m128 mag = _mm_max_ps(_mm_and_ps(lo, abs_mask), _mm_and_ps(hi, abs_mask));  // |x|, |y|, |z|, |w|
  // cull_ranges in lanes: ext in lane 0, then in every lane; the four
  // comparisons across the ray in one step and one branch, since whether a
  // segment is culled is as good as random to the branch predictor.
  const __m128 a1 = _mm_shuffle_ps(mag, mag, 0x55), a3 = _mm_shuffle_ps(mag, mag, 0xff);
  const __m128 h3 = _mm_shuffle_ps(hi, hi, 0xff);
  __m128 ext = _mm_add_ss(h3, _mm_mul_ss(_mm_set_ss(kCullMargin), _mm_add_ss(_mm_max_ss(mag, a1), a3)));
  ext = _mm_shuffle_ps(ext, ext, 0x00);
  const __m128 out = _mm_or_ps(_mm_cmpgt_ps(lo, ext), _mm_cmplt_ps(hi, _mm_xor_ps(ext, _mm_set1_ps(-0.0f))));
  if (_mm_movemask_ps(out) & 3) return false;
  auto lane2 = [](__m128 v) { return _mm_cvtss_f32(_mm_shuffle_ps(v, v, 0xaa)); };
  return detail::depth_may_hit(r, lane2(lo), lane2(hi), lane2(mag), tfar);
#else
  return segment_may_hit_scalar(r, rc, seg, tfar);
#endif
}

}  // namespace hb

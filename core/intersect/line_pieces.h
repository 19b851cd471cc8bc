// The reference ray–curve test the paper uses (Nakamaru & Ohno 2002, as
// vectorised by Woop et al. 2014): a curve, or a segment of it, is cut into
// line pieces whose end points are the curve evaluated at exact parameters
// k / 2^L from the original control points; each piece is a thick line of
// linearly interpolated radius, tested in ray space.
//
// Because every end point is computed from the same control points, the same
// weights and the same ray-space transform, a segment of level s tests exactly
// the pieces [δ·2^(L−s), (δ+1)·2^(L−s)) of the whole curve, bit for bit. That
// is what makes B and B_θ variants return identical hits.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "core/curve/bezier.h"
#include "core/curve/segment.h"
#include "core/ray/ray.h"

#include "core/curve/curve_lanes.h"

namespace hb {

/// The largest L supported by the weight tables (2^L pieces per curve).
inline constexpr unsigned kMaxPieceLevel = 5;

/// Bernstein weights at u = k / 2^L for every L ≤ kMaxPieceLevel, k ≤ 2^L.
struct PieceWeights {
  std::array<std::array<BezierWeights, (1u << kMaxPieceLevel) + 1>, kMaxPieceLevel + 1> w{};
  constexpr PieceWeights() {
    for (unsigned L = 0; L <= kMaxPieceLevel; ++L)
      for (unsigned k = 0; k <= (1u << L); ++k) w[L][k] = bezier_weights(float(k) / float(1u << L));
  }
};
inline constexpr PieceWeights kPieceWeights{};

/// A curve's four control points in ray space (x, y across the ray, z the
/// depth along it in units of |dir|·t, w the radius), structure of arrays:
/// transformed once per curve, then every piece end point is evaluated here.
struct RayCurve {
  alignas(16) float x[4], y[4], z[4], w[4];
  /// w0·p0 + w1·p1 + w2·p2 + w3·p3 per coordinate, left to right in fused
  /// multiply-adds (std::fma rounds once, as the SIMD kernel's vfmadd does).
  Vec4f eval(const BezierWeights& b) const {
    auto one = [&](const float (&p)[4]) {
      return std::fma(b.w3, p[3], std::fma(b.w2, p[2], std::fma(b.w1, p[1], b.w0 * p[0])));
    };
    return {one(x), one(y), one(z), one(w)};
  }
};

/// The scalar reference of to_ray_space.
inline RayCurve to_ray_space_scalar(const RayPrecomp& r, const Curve& c) {
  RayCurve rc;
  for (int i = 0; i < 4; ++i) {
    Vec3f q = r.space.to_local(c.cp[i].xyz() - r.ray.org);
    rc.x[i] = q.x;
    rc.y[i] = q.y;
    rc.z[i] = q.z;
    rc.w[i] = c.cp[i].w;
  }
  return rc;
}

/// The four control points at once (SSE, lanes = control points): the very
/// operations of to_ray_space_scalar in the same order, so the same bits
/// (tests/core/intersect/line_pieces_test.cpp checks it).
[[gnu::always_inline]] inline RayCurve to_ray_space(const RayPrecomp& r, const Curve& c) {
#if defined(__SSE2__)
  const CurveLanes l = to_frame_lanes(c, r.ray.org, r.space);
  RayCurve rc;
  _mm_store_ps(rc.x, l.x);
  _mm_store_ps(rc.y, l.y);
  _mm_store_ps(rc.z, l.z);
  _mm_store_ps(rc.w, l.w);
  return rc;
#else
  return to_ray_space_scalar(r, c);
#endif
}

/// One thick line piece from a to b (ray space). On a hit closer than `hit`
/// (see `closer`), within [tnear, tfar], writes t, curve and u = u0 + v·du.
/// Returns whether it hit. The SIMD kernel (line_pieces_simd.h) performs
/// these very operations per lane, in this order, so both give the same bits.
inline bool intersect_piece(const RayPrecomp& r, Vec4f a, Vec4f b, uint32_t curve, float u0, float du,
                            Hit& hit) {
  // Closest approach of the piece's 2D projection to the ray (the origin).
  // (Sums of products in fused multiply-adds, as the SIMD kernel.)
  float ex = b.x - a.x, ey = b.y - a.y;
  float len2 = std::fma(ey, ey, ex * ex);
  float v = len2 > 0.0f ? -std::fma(a.y, ey, a.x * ex) / len2 : 0.0f;
  v = std::clamp(v, 0.0f, 1.0f);
  // Point on the piece's centre line and its interpolated radius.
  float px = std::fma(v, ex, a.x), py = std::fma(v, ey, a.y), pz = std::fma(v, b.z - a.z, a.z);
  float radius = std::fma(v, b.w - a.w, a.w);
  if (std::fma(py, py, px * px) > radius * radius) return false;
  float t = pz * r.inv_dir_len;
  if (!(t >= r.ray.tnear && t <= r.ray.tfar) || !closer(t, curve, hit)) return false;
  hit.t = t;
  hit.curve = curve;
  hit.u = u0 + v * du;
  return true;
}

/// Tests the pieces of segment `seg` of `c`: 2^(L − s) pieces for a segment
/// of level s. Returns the number of pieces tested (for the counters). The
/// scalar reference; traversal uses intersect_segment_simd where available.
/// `rc` is the segment's curve in ray space (to_ray_space).
inline unsigned intersect_segment(const RayPrecomp& r, const RayCurve& rc, SegmentRef seg, unsigned L,
                                  Hit& hit) {
  const unsigned s = seg.level();
  const unsigned count = 1u << (L - s);
  const unsigned first = seg.offset() << (L - s);
  const auto& w = kPieceWeights.w[L];
  const float du = 1.0f / float(1u << L);
  const uint32_t curve = uint32_t(seg.curve());
  Vec4f a = rc.eval(w[first]);
  for (unsigned k = 0; k < count; ++k) {
    Vec4f b = rc.eval(w[first + k + 1]);
    intersect_piece(r, a, b, curve, float(first + k) * du, du, hit);
    a = b;
  }
  return count;
}

inline unsigned intersect_segment(const RayPrecomp& r, const Curve& c, SegmentRef seg, unsigned L,
                                  Hit& hit) {
  return intersect_segment(r, to_ray_space(r, c), seg, L, hit);
}

/// All 2^L pieces of a whole curve (the B primitive; the brute-force tracer).
inline unsigned intersect_curve(const RayPrecomp& r, const Curve& c, uint32_t curve, unsigned L, Hit& hit) {
  return intersect_segment(r, c, SegmentRef::make(curve, 0, 0), L, hit);
}

}  // namespace hb

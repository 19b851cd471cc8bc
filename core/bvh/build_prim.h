// The builder's view of one primitive (a curve or a B_θ segment): its world
// box, its dominant direction and its reference. 48 bytes: the segment's
// control points are not kept but taken from the curve when the builder needs
// bounds in another frame (segment_bounds_in), which keeps the build's working
// set a few times the finished structure.
#pragma once

#include <span>
#include <vector>

#include "core/curve/bezier.h"
#include "core/curve/curve_lanes.h"
#include "core/curve/segment.h"

namespace hb {

struct BuildPrim {
  Box3f box;       ///< world bounds, padded: segment_bounds_in(curve, ref, Frame{})
  Vec3f dir;       ///< unit c3 − c0 of the segment ((0,0,1) when degenerate)
  SegmentRef ref;
};
static_assert(sizeof(BuildPrim) == 48);

/// Grows a box by a few float ulps of its largest coordinate. The line pieces
/// traversal tests are evaluated from the original control points, not from a
/// segment's own, so they may stray from the segment's hull by rounding; this
/// pad keeps every box conservative for them.
inline Box3f pad_bounds(Box3f b) {
  Vec3f a = max(max(b.lower, -b.lower), max(b.upper, -b.upper));
  float s = max_component(a);
  float e = s * 0x1p-18f + 0x1p-100f;
  b.lower = b.lower - Vec3f(e);
  b.upper = b.upper + Vec3f(e);
  return b;
}

/// A segment's own control points (and radii) in a frame: the curve's control
/// points into the frame (Frame::to_local), the segment's from them by its
/// weights (segment.h, in blend_lanes' order). The segment lies in their hull.
inline Curve segment_points_in(const Curve& c, SegmentRef r, const Frame& f) {
  Vec4f p[4];
  for (int j = 0; j < 4; ++j) p[j] = Vec4f(f.to_local(c.cp[j].xyz()), c.cp[j].w);
  Curve q{{p[0], p[1], p[2], p[3]}};
  if (r.level() != 0) {
    const auto& m = segment_weights(r);
    for (int i = 0; i < 4; ++i) q.cp[i] = p[0] * m[0][i] + p[1] * m[1][i] + p[2] * m[2][i] + p[3] * m[3][i];
  }
  return q;
}

/// The scalar definition of a segment's padded bounds in a frame: the box of
/// segment_points_in grown by their largest radius, padded. The segment lies
/// in the hull of these points, so the box holds it (tests/core checks it
/// against the curve itself).
inline Box3f segment_bounds_in_scalar(const Curve& c, SegmentRef r, const Frame& f) {
  const Curve q = segment_points_in(c, r, f);
  Box3f b;
  for (const Vec4f& v : q.cp) b.extend(v.xyz());
  float radius = max_radius(q);
  return pad_bounds({b.lower - Vec3f(radius), b.upper + Vec3f(radius)});
}

/// segment_bounds_in_scalar with the four points at once (curve_lanes.h): the
/// same products and sums in the same order; min and max are order-free but
/// for the sign of a zero, which the pad (a positive amount subtracted and
/// added) removes, so both give the same bits (tests/core checks it).
inline Box3f segment_bounds_in(const Curve& curve, SegmentRef ref, const Frame& f) {
#if defined(__SSE2__)
  // The points minus a zero origin: x − 0 is x, bit for bit.
  CurveLanes c = to_frame_lanes(curve, Vec3f(0.0f), f);
  if (ref.level() != 0) {
    const auto& m = segment_weights(ref);
    c = {blend_lanes(c.x, m), blend_lanes(c.y, m), blend_lanes(c.z, m), blend_lanes(c.w, m)};
  }
  __m128 lx = c.x, ly = c.y, lz = c.z, r = c.w;
  _MM_TRANSPOSE4_PS(lx, ly, lz, r);  // now one point (x, y, z, radius) per register
  const __m128 lo = _mm_min_ps(_mm_min_ps(lx, ly), _mm_min_ps(lz, r));
  const __m128 hi = _mm_max_ps(_mm_max_ps(lx, ly), _mm_max_ps(lz, r));
  alignas(16) float l[4], h[4];
  _mm_store_ps(l, lo);
  _mm_store_ps(h, hi);
  const float radius = h[3];
  return pad_bounds({{l[0] - radius, l[1] - radius, l[2] - radius}, {h[0] + radius, h[1] + radius, h[2] + radius}});
#else
  return segment_bounds_in_scalar(curve, ref, f);
#endif
}

/// One BuildPrim per reference (in parallel).
std::vector<BuildPrim> make_build_prims(const std::vector<Curve>& curves, std::span<const SegmentRef> refs);

}  // namespace hb

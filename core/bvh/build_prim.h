// The builder's view of one primitive (a curve or a B_θ segment): its own
// control points, so bounds can be taken in any frame, its world box, and its
// dominant direction.
#pragma once

#include <span>
#include <vector>

#include "core/curve/bezier.h"
#include "core/curve/segment.h"

#include "core/curve/curve_lanes.h"

namespace hb {

struct BuildPrim {
  Curve cp;        ///< the segment's control points (de Casteljau over its interval)
  Box3f box;       ///< world bounds, padded (see pad_bounds)
  Vec3f dir;       ///< unit c3 − c0 ((0,0,1) when degenerate)
  SegmentRef ref;
};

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

/// Padded bounds of a primitive in a frame: pad_bounds(bounds_in(p.cp, f)),
/// the four control points transformed at once (curve_lanes.h). The products and sums
/// are bounds_in's in its order; min and max over the points are order-free
/// but for the sign of a zero, which the pad (a positive amount subtracted
/// and added) removes, so both give the same bits (tests/core checks it).
inline Box3f prim_bounds_in(const BuildPrim& p, const Frame& f) {
#if defined(__SSE2__)
  // The points minus a zero origin: x − 0 is x, bit for bit.
  const CurveLanes c = to_frame_lanes(p.cp, Vec3f(0.0f), f);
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
  return pad_bounds(bounds_in(p.cp, f));
#endif
}

/// One BuildPrim per reference (in parallel).
std::vector<BuildPrim> make_build_prims(const std::vector<Curve>& curves, std::span<const SegmentRef> refs);

}  // namespace hb

// The builder's view of one primitive (a curve or a B_θ segment): its own
// control points, so bounds can be taken in any frame, its world box, and its
// dominant direction.
#pragma once

#include <span>
#include <vector>

#include "core/curve/bezier.h"
#include "core/curve/segment.h"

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

/// Padded bounds of a primitive in a frame.
inline Box3f prim_bounds_in(const BuildPrim& p, const Frame& f) { return pad_bounds(bounds_in(p.cp, f)); }

/// One BuildPrim per reference (in parallel).
std::vector<BuildPrim> make_build_prims(const std::vector<Curve>& curves, std::span<const SegmentRef> refs);

}  // namespace hb

// Curvature-adaptive pre-subdivision (Martinek et al. 2018, Section 3.1,
// Algorithm 1) and the 64-bit segment reference that replaces stored segments.
#pragma once

#include <cassert>
#include <cstdint>
#include <vector>

#include "core/curve/bezier.h"

namespace hb {

/// Algorithm 1's n: a curve is cut into at most 2^n uniform segments.
inline constexpr int kMaxSubdivisionLevel = 3;

/// Reference to segment δ of level s of curve i: the parameter interval
/// [δ / 2^s, (δ + 1) / 2^s] of curve i. 64 bits, laid out (low to high):
///
///   bits 0–2  δ, the segment offset (0 … 2^s − 1); n = 3 bits as in the paper
///   bits 3–4  s, the level (0 … 3); the paper leaves its place open, we keep
///             it beside δ so a leaf needs nothing but the reference
///   bits 5–63 i, the curve index (59 bits)
///
/// The paper stores a curve pointer and uses its 3 low bits (curves are 64 B
/// aligned); we store an index so references survive a copy of the curve array.
struct SegmentRef {
  uint64_t bits = 0;

  static constexpr SegmentRef make(uint64_t curve, unsigned level, unsigned offset) {
    assert(level <= kMaxSubdivisionLevel && offset < (1u << level));
    return SegmentRef{(curve << 5) | (uint64_t(level) << 3) | uint64_t(offset)};
  }
  constexpr uint64_t curve() const { return bits >> 5; }
  constexpr unsigned level() const { return unsigned(bits >> 3) & 3u; }
  constexpr unsigned offset() const { return unsigned(bits) & 7u; }
  constexpr float u0() const { return float(offset()) / float(1u << level()); }
  constexpr float u1() const { return float(offset() + 1) / float(1u << level()); }
  friend constexpr bool operator==(SegmentRef a, SegmentRef b) { return a.bits == b.bits; }
};
static_assert(sizeof(SegmentRef) == 8);

/// Algorithm 1 (FINDSUBD): the level s at which every segment of a uniform
/// 2^s split has d_max ≤ θ, capped at max_level. Splits at the midpoint, so the
/// result is the depth of the deepest recursion, as in the paper.
inline unsigned find_subdivision_level(const Curve& c, float theta, unsigned level = 0,
                                       unsigned max_level = kMaxSubdivisionLevel) {
  if (curvature_dmax(c) > theta && level < max_level) {
    auto [left, right] = split(c, 0.5f);
    return std::max(find_subdivision_level(left, theta, level + 1, max_level),
                    find_subdivision_level(right, theta, level + 1, max_level));
  }
  return level;
}

/// The segments B_θ of all curves, in curve order then offset order. θ = ∞
/// gives one level-0 reference per curve, exactly B.
inline std::vector<SegmentRef> subdivide_curves(const std::vector<Curve>& curves, float theta,
                                                unsigned max_level = kMaxSubdivisionLevel) {
  std::vector<SegmentRef> refs;
  refs.reserve(curves.size());
  for (size_t i = 0; i < curves.size(); ++i) {
    unsigned s = find_subdivision_level(curves[i], theta, 0, max_level);
    for (unsigned d = 0; d < (1u << s); ++d) refs.push_back(SegmentRef::make(i, s, d));
  }
  return refs;
}

/// The segment's own control points (de Casteljau over its interval).
inline Curve segment_curve(const Curve& c, SegmentRef r) { return subcurve(c, r.u0(), r.u1()); }

}  // namespace hb

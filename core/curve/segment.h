// Curvature-adaptive pre-subdivision (Martinek et al. 2018, Section 3.1,
// Algorithm 1) and the 64-bit segment reference that replaces stored segments.
#pragma once

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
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
  /// The same segment of another curve index.
  constexpr SegmentRef with_curve(uint64_t curve) const { return SegmentRef{(curve << 5) | (bits & 31u)}; }
  /// Itself: what SegmentRef32::ref() gives, so code reads either width alike.
  constexpr SegmentRef ref() const { return *this; }
  constexpr float u0() const { return float(offset()) / float(1u << level()); }
  constexpr float u1() const { return float(offset() + 1) / float(1u << level()); }
  friend constexpr bool operator==(SegmentRef a, SegmentRef b) { return a.bits == b.bits; }
};
static_assert(sizeof(SegmentRef) == 8);

/// A SegmentRef in 32 bits, its layout for curve indices below 2^27: what
/// boxed leaves store (our extension; the paper's leaves keep 64 bits).
struct SegmentRef32 {
  uint32_t bits = 0;

  static constexpr uint64_t kCurveLimit = uint64_t(1) << 27;
  static constexpr SegmentRef32 from(SegmentRef r) {
    assert(r.curve() < kCurveLimit);
    return SegmentRef32{uint32_t(r.bits)};
  }
  constexpr SegmentRef ref() const { return SegmentRef{bits}; }
  constexpr uint64_t curve() const { return bits >> 5; }
};
static_assert(sizeof(SegmentRef32) == 4);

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

/// Algorithm 1's level of a curve for every θ at once: t[k − 1] is the θ below
/// which the recursion goes at least k levels deep (FINDSUBD recurses at a
/// segment while d_max > θ, so level ≥ k iff some path of k nested halves has
/// every d_max > θ: t[k − 1] is the largest such path's smallest d_max). Then
/// find_subdivision_level(c, θ) = #{k : t[k − 1] > θ}, for the same floats.
/// Entries past max_level are −∞; a NaN d_max stops a path, as in FINDSUBD.
inline std::array<float, kMaxSubdivisionLevel> subdivision_thresholds(const Curve& c,
                                                                      unsigned max_level = kMaxSubdivisionLevel) {
  std::array<float, kMaxSubdivisionLevel> t;
  t.fill(-INFINITY);
  auto visit = [&](auto& self, const Curve& s, unsigned depth, float path_min) -> void {
    if (depth >= t.size()) return;  // max_level above the cap
    const float d = curvature_dmax(s);
    path_min = std::isnan(d) ? -INFINITY : std::min(path_min, d);
    t[depth] = std::max(t[depth], path_min);
    if (depth + 1 >= max_level || !(path_min > -INFINITY)) return;
    auto [left, right] = split(s, 0.5f);
    self(self, left, depth + 1, path_min);
    self(self, right, depth + 1, path_min);
  };
  if (max_level > 0) visit(visit, c, 0, INFINITY);
  return t;
}

/// The segments B_θ of all curves, in curve order then offset order. θ = ∞
/// gives one level-0 reference per curve, exactly B.
/// The curves' levels are found in parallel (segment.cpp).
std::vector<SegmentRef> subdivide_curves(const std::vector<Curve>& curves, float theta,
                                         unsigned max_level = kMaxSubdivisionLevel);

/// The segment's own control points (de Casteljau over its interval).
inline Curve segment_curve(const Curve& c, SegmentRef r) { return subcurve(c, r.u0(), r.u1()); }

/// Control points of segment (s, δ) of a cubic as weights of the curve's
/// (blossoming):
/// Q_i = Σ_j m[j][i] P_j, for u ∈ [δ/2^s, (δ+1)/2^s]. Indexed by 2^s − 1 + δ.
struct SegmentWeights {
  static constexpr unsigned kCount = (2u << kMaxSubdivisionLevel) - 1;
  alignas(16) float m[kCount][4][4]{};
  constexpr SegmentWeights() {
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
inline constexpr SegmentWeights kSegmentWeights{};

/// The weights of segment r (level 0: the identity).
inline const float (&segment_weights(SegmentRef r))[4][4] { return kSegmentWeights.m[(1u << r.level()) - 1 + r.offset()]; }

}  // namespace hb

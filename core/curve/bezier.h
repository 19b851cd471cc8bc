// Cubic Bézier hair curves: four control points, each (x, y, z, radius).
// Evaluation, de Casteljau splitting, bounds and the paper's curvature measure
// d_max (Martinek et al. 2018, Section 3.1, Figure 2).
#pragma once

#include <array>
#include <utility>

#include "core/math/vec.h"

namespace hb {

/// One cubic Bézier curve with per-control-point radius. 64 bytes: the paper's
/// "original curves stored once" (Section 4.2 counts them as primitive memory).
/// (Aligned to 16, not 64: a cache line per curve gave traversal nothing and
/// slowed the build.)
struct alignas(16) Curve {
  std::array<Vec4f, 4> cp;  ///< 4 × 16 B: c0..c3 as (x, y, z, radius)
};
static_assert(sizeof(Curve) == 64, "a curve is four float4 control points");

/// Bernstein weights of the cubic at u. Every evaluation goes through these so
/// that the same u on the same curve gives bit-identical points everywhere.
struct BezierWeights {
  float w0, w1, w2, w3;
};
inline constexpr BezierWeights bezier_weights(float u) {
  float v = 1.0f - u;
  return {v * v * v, 3.0f * u * v * v, 3.0f * u * u * v, u * u * u};
}
inline constexpr Vec4f eval(const Curve& c, const BezierWeights& w) {
  return {w.w0 * c.cp[0].x + w.w1 * c.cp[1].x + w.w2 * c.cp[2].x + w.w3 * c.cp[3].x,
          w.w0 * c.cp[0].y + w.w1 * c.cp[1].y + w.w2 * c.cp[2].y + w.w3 * c.cp[3].y,
          w.w0 * c.cp[0].z + w.w1 * c.cp[1].z + w.w2 * c.cp[2].z + w.w3 * c.cp[3].z,
          w.w0 * c.cp[0].w + w.w1 * c.cp[1].w + w.w2 * c.cp[2].w + w.w3 * c.cp[3].w};
}
/// Point and radius at parameter u ∈ [0, 1].
inline constexpr Vec4f eval(const Curve& c, float u) { return eval(c, bezier_weights(u)); }

/// Derivative (tangent, and radius rate) at u.
inline constexpr Vec4f eval_derivative(const Curve& c, float u) {
  float v = 1.0f - u;
  return (c.cp[1] - c.cp[0]) * (3.0f * v * v) + (c.cp[2] - c.cp[1]) * (6.0f * u * v) +
         (c.cp[3] - c.cp[2]) * (3.0f * u * u);
}

inline constexpr Vec4f lerp(Vec4f a, Vec4f b, float t) { return a * (1.0f - t) + b * t; }

/// de Casteljau split at u: the curves over [0, u] and [u, 1].
inline constexpr std::pair<Curve, Curve> split(const Curve& c, float u) {
  Vec4f a = lerp(c.cp[0], c.cp[1], u), b = lerp(c.cp[1], c.cp[2], u), d = lerp(c.cp[2], c.cp[3], u);
  Vec4f e = lerp(a, b, u), f = lerp(b, d, u);
  Vec4f g = lerp(e, f, u);
  return {Curve{{c.cp[0], a, e, g}}, Curve{{g, f, d, c.cp[3]}}};
}

/// The curve restricted to [u0, u1], reparametrised to [0, 1].
inline constexpr Curve subcurve(const Curve& c, float u0, float u1) {
  if (u0 <= 0.0f && u1 >= 1.0f) return c;
  Curve right = u0 > 0.0f ? split(c, u0).second : c;
  if (u1 >= 1.0f) return right;
  float t = (u1 - u0) / (1.0f - u0);
  return split(right, t).first;
}

inline constexpr float max_radius(const Curve& c) {
  return std::max(std::max(c.cp[0].w, c.cp[1].w), std::max(c.cp[2].w, c.cp[3].w));
}

/// World-space bounds: the control points (convex hull property) grown by the
/// largest control radius.
inline constexpr Box3f bounds(const Curve& c) {
  Box3f b;
  for (const Vec4f& p : c.cp) b.extend(p.xyz());
  float r = max_radius(c);
  b.lower = b.lower - Vec3f(r);
  b.upper = b.upper + Vec3f(r);
  return b;
}

/// Bounds in an orthonormal frame (the hair space of Section 3.2): the box, in
/// frame coordinates, of the control points grown by the largest radius.
inline constexpr Box3f bounds_in(const Curve& c, const Frame& f) {
  Box3f b;
  for (const Vec4f& p : c.cp) b.extend(f.to_local(p.xyz()));
  float r = max_radius(c);
  b.lower = b.lower - Vec3f(r);
  b.upper = b.upper + Vec3f(r);
  return b;
}

/// Distance of point p from the infinite line through a and b (from a when a == b).
inline float distance_to_line(Vec3f p, Vec3f a, Vec3f b) {
  Vec3f ab = b - a, ap = p - a;
  float len2 = dot(ab, ab);
  if (!(len2 > 0.0f)) return length(ap);
  return length(cross(ab, ap)) / std::sqrt(len2);
}

/// The paper's curvature measure: d_max = max(d1, d2), the distances of the
/// inner control points c1, c2 from the line c0–c3 (Figure 2).
inline float curvature_dmax(const Curve& c) {
  Vec3f a = c.cp[0].xyz(), b = c.cp[3].xyz();
  return std::max(distance_to_line(c.cp[1].xyz(), a, b), distance_to_line(c.cp[2].xyz(), a, b));
}

/// Dominant direction c3 − c0 (Section 3.2's hair space axis).
inline constexpr Vec3f dominant_direction(const Curve& c) { return c.cp[3].xyz() - c.cp[0].xyz(); }

}  // namespace hb

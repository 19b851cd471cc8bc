// Small fixed-size vector and frame types shared by every part of the core.
// Plain structs with inline operators: the kernels are templates over these,
// and the compiler sees through them.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace hb {

struct Vec3f {
  float x = 0, y = 0, z = 0;
  constexpr Vec3f() = default;
  constexpr Vec3f(float x_, float y_, float z_) : x(x_), y(y_), z(z_) {}
  constexpr explicit Vec3f(float s) : x(s), y(s), z(s) {}
  constexpr float operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  constexpr float& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
};

inline constexpr Vec3f operator+(Vec3f a, Vec3f b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline constexpr Vec3f operator-(Vec3f a, Vec3f b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline constexpr Vec3f operator-(Vec3f a) { return {-a.x, -a.y, -a.z}; }
inline constexpr Vec3f operator*(Vec3f a, float s) { return {a.x * s, a.y * s, a.z * s}; }
inline constexpr Vec3f operator*(float s, Vec3f a) { return a * s; }
inline constexpr Vec3f operator*(Vec3f a, Vec3f b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
inline constexpr Vec3f operator/(Vec3f a, float s) { return {a.x / s, a.y / s, a.z / s}; }
inline constexpr bool operator==(Vec3f a, Vec3f b) { return a.x == b.x && a.y == b.y && a.z == b.z; }
inline constexpr float dot(Vec3f a, Vec3f b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline constexpr Vec3f cross(Vec3f a, Vec3f b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline float length(Vec3f a) { return std::sqrt(dot(a, a)); }
inline Vec3f normalize(Vec3f a) { return a / length(a); }
inline constexpr Vec3f min(Vec3f a, Vec3f b) {
  return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)};
}
inline constexpr Vec3f max(Vec3f a, Vec3f b) {
  return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)};
}
inline constexpr float max_component(Vec3f a) { return std::max(a.x, std::max(a.y, a.z)); }
inline bool is_finite(Vec3f a) { return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z); }

/// A control point of a hair curve: position and radius (not diameter).
struct Vec4f {
  float x = 0, y = 0, z = 0, w = 0;
  constexpr Vec4f() = default;
  constexpr Vec4f(float x_, float y_, float z_, float w_) : x(x_), y(y_), z(z_), w(w_) {}
  constexpr Vec4f(Vec3f p, float w_) : x(p.x), y(p.y), z(p.z), w(w_) {}
  constexpr Vec3f xyz() const { return {x, y, z}; }
};
inline constexpr Vec4f operator+(Vec4f a, Vec4f b) { return {a.x + b.x, a.y + b.y, a.z + b.z, a.w + b.w}; }
inline constexpr Vec4f operator-(Vec4f a, Vec4f b) { return {a.x - b.x, a.y - b.y, a.z - b.z, a.w - b.w}; }
inline constexpr Vec4f operator*(Vec4f a, float s) { return {a.x * s, a.y * s, a.z * s, a.w * s}; }
inline constexpr Vec4f operator*(float s, Vec4f a) { return a * s; }
inline constexpr bool operator==(Vec4f a, Vec4f b) {
  return a.x == b.x && a.y == b.y && a.z == b.z && a.w == b.w;
}

/// Axis-aligned box. Empty when lower > upper on any axis.
struct Box3f {
  Vec3f lower{std::numeric_limits<float>::infinity()};
  Vec3f upper{-std::numeric_limits<float>::infinity()};

  constexpr void extend(Vec3f p) { lower = min(lower, p); upper = max(upper, p); }
  constexpr void extend(const Box3f& b) { lower = min(lower, b.lower); upper = max(upper, b.upper); }
  constexpr bool empty() const { return lower.x > upper.x || lower.y > upper.y || lower.z > upper.z; }
  constexpr Vec3f extent() const { return upper - lower; }
  constexpr Vec3f center() const { return (lower + upper) * 0.5f; }
  /// The largest |coordinate| of either corner: the scale of the rounding
  /// errors of maps into or out of the box.
  constexpr float largest_magnitude() const { return max_component(max(max(lower, -lower), max(upper, -upper))); }
  /// Half the surface area: the SAH's measure of how likely a ray hits the box.
  constexpr float half_area() const {
    if (empty()) return 0.0f;
    Vec3f e = extent();
    return e.x * e.y + e.y * e.z + e.z * e.x;
  }
  constexpr bool contains(const Box3f& b) const {
    return b.lower.x >= lower.x && b.lower.y >= lower.y && b.lower.z >= lower.z &&
           b.upper.x <= upper.x && b.upper.y <= upper.y && b.upper.z <= upper.z;
  }
  constexpr bool contains(Vec3f p) const {
    return p.x >= lower.x && p.y >= lower.y && p.z >= lower.z &&
           p.x <= upper.x && p.y <= upper.y && p.z <= upper.z;
  }
};

/// Orthonormal frame; rows vx, vy, vz. to_local(p) = (vx·p, vy·p, vz·p).
struct Frame {
  Vec3f vx{1, 0, 0}, vy{0, 1, 0}, vz{0, 0, 1};
  constexpr Vec3f to_local(Vec3f p) const { return {dot(vx, p), dot(vy, p), dot(vz, p)}; }
  constexpr Vec3f to_world(Vec3f p) const { return vx * p.x + vy * p.y + vz * p.z; }
  /// A frame whose z axis is `dir` (normalised here); x and y are any completion.
  static Frame from_z(Vec3f dir) { return from_z(dir, length(dir)); }
  /// The same, given len = length(dir) (a ray's setup needs it too).
  static Frame from_z(Vec3f dir, float len) {
    Frame f;
    f.vz = (len > 0.0f && std::isfinite(len)) ? dir / len : Vec3f{0, 0, 1};
    // Duff et al. 2017, "Building an orthonormal basis, revisited".
    float sign = std::copysign(1.0f, f.vz.z);
    float a = -1.0f / (sign + f.vz.z);
    float b = f.vz.x * f.vz.y * a;
    f.vx = {1.0f + sign * f.vz.x * f.vz.x * a, sign * b, -sign * f.vz.x};
    f.vy = {b, sign + f.vz.y * f.vz.y * a, -f.vz.y};
    return f;
  }
  /// The same z axis, x and y turned by `angle` radians about it.
  constexpr Frame rotated_about_z(float cos_a, float sin_a) const {
    Frame f = *this;
    f.vx = vx * cos_a + vy * sin_a;
    f.vy = vy * cos_a - vx * sin_a;
    return f;
  }
};

}  // namespace hb

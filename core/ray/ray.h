// Rays and hits as the whole suite passes them around, and the per-ray
// precomputation the curve test needs (the ray-space frame of Nakamaru & Ohno).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>

#include "core/math/vec.h"

#if defined(__SSE2__)
#include <immintrin.h>
#endif

namespace hb {

/// 32 bytes, the layout of a ray file record: ox oy oz dx dy dz tnear tfar.
struct Ray {
  Vec3f org;
  Vec3f dir;
  float tnear = 0.0f;
  float tfar = std::numeric_limits<float>::infinity();
};
static_assert(sizeof(Ray) == 32);

inline constexpr uint32_t kNoHit = 0xFFFFFFFFu;

/// Closest hit: t along the ray (+inf on a miss), the curve index, and the
/// curve parameter u (for shading; not part of the hit file).
struct Hit {
  float t = std::numeric_limits<float>::infinity();
  uint32_t curve = kNoHit;
  float u = 0.0f;
  bool valid() const { return curve != kNoHit; }
};

/// Closest-hit order with ties broken towards the lower curve index, so that
/// every traversal order gives the same answer as brute force.
inline constexpr bool closer(float t, uint32_t curve, const Hit& h) {
  return t < h.t || (t == h.t && curve < h.curve);
}

/// What every intersection test of one ray shares: the ray, and the frame in
/// which the ray runs along +z through the origin ("ray space").
struct RayPrecomp {
  Ray ray;
  Frame space;          ///< rows: ray space axes; vz = dir / |dir|
  float inv_dir_len;    ///< 1 / |dir|: ray-space depth to ray parameter t
  Vec3f inv_dir;        ///< 1 / dir per axis, for slab tests

  explicit RayPrecomp(const Ray& r) : RayPrecomp(r, length(r.dir)) {}
  /// Finite origin and direction, a direction of finite nonzero length and
  /// tnear ≤ tfar. Once a ray, so the six coordinates go in two SSE compares
  /// (a chain of scalar tests was about 3 % of a coherent ray's instructions).
  bool valid() const {
    constexpr float kInf = std::numeric_limits<float>::infinity();
    const bool scalars = (inv_dir_len > 0.0f) & (inv_dir_len < kInf) & (ray.tnear <= ray.tfar);
#if defined(__SSE2__)
    static_assert(offsetof(Ray, org) == 0 && offsetof(Ray, dir) == 12);
    const float* p = reinterpret_cast<const float*>(&ray);  // ox oy oz dx, and oz dx dy dz
    const __m128 abs = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff)), inf = _mm_set1_ps(kInf);
    const __m128 finite = _mm_and_ps(_mm_cmplt_ps(_mm_and_ps(_mm_loadu_ps(p), abs), inf),
                                     _mm_cmplt_ps(_mm_and_ps(_mm_loadu_ps(p + 2), abs), inf));
    return (_mm_movemask_ps(finite) == 15) & scalars;
#else
    return is_finite(ray.org) && is_finite(ray.dir) && scalars;
#endif
  }

 private:
  RayPrecomp(const Ray& r, float len)
      : ray(r), space(Frame::from_z(r.dir, len)), inv_dir_len(1.0f / len),
        inv_dir(1.0f / r.dir.x, 1.0f / r.dir.y, 1.0f / r.dir.z) {}
};

}  // namespace hb

// Rays and hits as the whole suite passes them around, and the per-ray
// precomputation the curve test needs (the ray-space frame of Nakamaru & Ohno).
#pragma once

#include <cstdint>
#include <limits>

#include "core/math/vec.h"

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

  explicit RayPrecomp(const Ray& r)
      : ray(r), space(Frame::from_z(r.dir)), inv_dir_len(1.0f / length(r.dir)),
        inv_dir(1.0f / r.dir.x, 1.0f / r.dir.y, 1.0f / r.dir.z) {}
  bool valid() const {
    return is_finite(ray.org) && is_finite(ray.dir) && std::isfinite(inv_dir_len) && inv_dir_len > 0.0f &&
           ray.tnear <= ray.tfar;
  }
};

}  // namespace hb

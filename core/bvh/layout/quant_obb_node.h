// The quantized OBB node, our extension: in place of an OBB node's full
// matrix per child (obb_node.h), one rotation shared by all its children and
// a framed quantized node's 8-bit child boxes (quant_node.h) in the rotated
// coordinates. Its test rotates the ray once and then tests the children as a
// framed quantized node's, in the frame.
#pragma once

#if defined(__FMA__)
#include <immintrin.h>
#endif

#include <cmath>
#include <cstddef>

#include "core/bvh/layout/quant_node.h"

namespace hb {

/// Quantized OBB node: a framed quantized node whose grid lies in a frame of
/// its own (frame coordinates of p: R·p, R stored by columns), 120 B (176 B
/// 8-wide) where the paper's OBB node takes 224 B (448 B).
template <int W>
struct alignas(8) QuantOBBNode {
  FramedQuantNode<W> q;  ///< the children's codes and references, on a grid in the frame
  float rot[3][3];       ///< rot[a][k]: R's column a, the frame coordinate k of world axis a
  /// The alignment's padding, zero so that hashes see no stray bytes (the
  /// SIMD rotation's load of the last column reads it, into a lane it drops).
  uint32_t unused = 0;

  /// Counted with the OBB nodes it stands for.
  static constexpr uint64_t MemoryBytes::*kMemoryCategory = &MemoryBytes::obb;
};
static_assert(sizeof(QuantOBBNode<4>) == 120 && sizeof(QuantOBBNode<8>) == 176);

/// A frame's rotation as a quantized OBB node stores it: m[a][k] is
/// coordinate a of the frame's axis k.
inline void rotation_of(const Frame& f, float (&m)[3][3]) {
  const Vec3f axes[3] = {f.vx, f.vy, f.vz};
  for (int k = 0; k < 3; ++k)
    for (int a = 0; a < 3; ++a) m[a][k] = axes[k][a];
}

/// A point in the frame's coordinates, in the fused operations the ray's
/// rotation performs (std::fma rounds once, as vfmadd does).
inline Vec3f rotate_into(const float (&m)[3][3], Vec3f p) {
  Vec3f out;
  for (int k = 0; k < 3; ++k) out[k] = std::fma(m[2][k], p.z, std::fma(m[1][k], p.y, m[0][k] * p.x));
  return out;
}

/// The ray in node n's frame: origin and direction rotated (a linear map, so
/// a point's t is the same in both) and the inverse direction the slab tests
/// take. Only what node tests and leaf rays read is rotated (`space` and
/// `inv_dir_len` stay the world ray's). Both kernels call this one function,
/// the three coordinates in one register where FMA is there, lane by lane
/// the operations of rotate_into.
template <int W>
[[gnu::always_inline]] inline RayPrecomp rotated_ray(const RayPrecomp& r, const QuantOBBNode<W>& n) {
  RayPrecomp out = r;
#if defined(__FMA__)
  static_assert(offsetof(QuantOBBNode<W>, unused) == offsetof(QuantOBBNode<W>, rot) + sizeof n.rot);
  const __m128 c0 = _mm_loadu_ps(n.rot[0]), c1 = _mm_loadu_ps(n.rot[1]), c2 = _mm_loadu_ps(n.rot[2]);
  auto rotate = [&](Vec3f p) {
    return _mm_fmadd_ps(c2, _mm_set1_ps(p.z), _mm_fmadd_ps(c1, _mm_set1_ps(p.y), _mm_mul_ps(c0, _mm_set1_ps(p.x))));
  };
  const __m128 o = rotate(r.ray.org), d = rotate(r.ray.dir), id = _mm_div_ps(_mm_set1_ps(1.0f), d);
  alignas(16) float v[3][4];
  _mm_store_ps(v[0], o), _mm_store_ps(v[1], d), _mm_store_ps(v[2], id);
  out.ray.org = {v[0][0], v[0][1], v[0][2]};
  out.ray.dir = {v[1][0], v[1][1], v[1][2]};
  out.inv_dir = {v[2][0], v[2][1], v[2][2]};
#else
  out.ray.org = rotate_into(n.rot, r.ray.org);
  out.ray.dir = rotate_into(n.rot, r.ray.dir);
  out.inv_dir = {1.0f / out.ray.dir.x, 1.0f / out.ray.dir.y, 1.0f / out.ray.dir.z};
#endif
  return out;
}

/// Child i's box in the node's frame.
template <int W>
Box3f decode_child_box(const QuantOBBNode<W>& n, int i) {
  return decode_child_box(n.q, i);
}

}  // namespace hb

// The OBB node of Martinek et al. 2018 (Section 3.2), 4-wide with the byte
// count the paper states and 8-wide (our extension), and its child test: the
// ray taken into each child's unit box, by the scalar reference and by one
// SIMD version over the W lanes. An 8-wide hierarchy keeps its OBB nodes of
// at most four children as 4-wide ones (NodeType::obb4), tested 4-wide.
#pragma once

#include <cmath>

#include "core/bvh/layout/child_test.h"
#include "core/bvh/memory_bytes.h"
#include "core/bvh/node_ref.h"
#include "core/math/vec.h"

namespace hb {

/// OBB node (Section 3.2): "an OBB consumes almost twice as much, i.e. 224
/// bytes (192 bytes for the transformation matrices as well as 32 bytes for its
/// children)" (W = 4; 448 B for W = 8). Child i's matrix maps world space
/// affinely onto the unit box [0,1]^3 that bounds the child: p' = M·p + T. The
/// ray parameter t is the same in both spaces, so hits compare without conversion.
template <int W>
struct alignas(32) OBBNode {
  float m[3][4][W];  ///< 48·W B  m[row][col][child]; col 3 is the translation T
  NodeRef child[W];  ///< 8·W B

  /// The category memory accounting counts these nodes in (obb4 ones too).
  static constexpr uint64_t MemoryBytes::*kMemoryCategory = &MemoryBytes::obb;
};
using OBBNode4 = OBBNode<4>;
static_assert(sizeof(OBBNode4) == 224, "Padding issue? The paper's OBB node is 224 B");
static_assert(sizeof(OBBNode<8>) == 448);

/// `unit`, when given, receives the ray in every live child's unit box.
template <int W>
ChildHits<W> intersect_children_scalar(const OBBNode<W>& n, const RayPrecomp& r, float tfar,
                                       UnitRays<W>* unit = nullptr) {
  ChildHits<W> h;
  const Vec3f o = r.ray.org, d = r.ray.dir;
  for (int i = 0; i < W; ++i) {
    if (n.child[i].is_empty()) continue;
    // o' = M·o + T, d' = M·d, in the SIMD tests' fused operations (std::fma
    // rounds once, as vfmadd does).
    float oo[3], idd[3];
    for (int k = 0; k < 3; ++k) {
      oo[k] = std::fma(n.m[k][2][i], o.z, std::fma(n.m[k][1][i], o.y, std::fma(n.m[k][0][i], o.x, n.m[k][3][i])));
      const float dd = std::fma(n.m[k][2][i], d.z, std::fma(n.m[k][1][i], d.y, n.m[k][0][i] * d.x));
      idd[k] = 1.0f / dd;
      if (unit) unit->o[k][i] = oo[k], unit->dir[k][i] = dd, unit->inv_dir[k][i] = idd[k];
    }
    if (detail::slab(-oo[0] * idd[0], (1.0f - oo[0]) * idd[0], -oo[1] * idd[1], (1.0f - oo[1]) * idd[1],
                     -oo[2] * idd[2], (1.0f - oo[2]) * idd[2], r.ray.tnear, tfar, h.entry[i]))
      h.mask |= 1 << i;
  }
  return h;
}

/// intersect_children_scalar, the W children at once (the scalar test without AVX2).
template <int W>
[[gnu::always_inline]] inline ChildHits<W> intersect_children_simd(const OBBNode<W>& n, const RayPrecomp& r,
                                                                   float tfar, UnitRays<W>* unit = nullptr) {
#if defined(__AVX2__)
  using V = Vf<W>;
  const V ox = V::broadcast(r.ray.org.x), oy = V::broadcast(r.ray.org.y), oz = V::broadcast(r.ray.org.z);
  const V dx = V::broadcast(r.ray.dir.x), dy = V::broadcast(r.ray.dir.y), dz = V::broadcast(r.ray.dir.z);
  const V one = V::broadcast(1.0f);
  V t0[3], t1[3];
  for (int k = 0; k < 3; ++k) {
    const V m0 = V::load(n.m[k][0]), m1 = V::load(n.m[k][1]), m2 = V::load(n.m[k][2]);
    const V oo = fmadd(m2, oz, fmadd(m1, oy, fmadd(m0, ox, V::load(n.m[k][3]))));
    const V dd = fmadd(m2, dz, fmadd(m1, dy, m0 * dx));
    const V idd = one / dd;
    if (unit) oo.store(unit->o[k]), dd.store(unit->dir[k]), idd.store(unit->inv_dir[k]);
    t0[k] = -oo * idd;
    t1[k] = (one - oo) * idd;
  }
  ChildHits<W> h;
  h.mask = detail::slab<W>(t0[0], t1[0], t0[1], t1[1], t0[2], t1[2], r.ray.tnear, tfar, h.entry) &
           detail::live_children(n.child);
  return h;
#else
  return intersect_children_scalar(n, r, tfar, unit);
#endif
}

}  // namespace hb

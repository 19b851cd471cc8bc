// The AABB node of Martinek et al. 2018 (Section 3.2), 4-wide with the byte
// count the paper states and 8-wide (our extension, as Embree's BVH8 on
// AVX2), and its child test: the scalar reference and one SIMD version over
// the W lanes. Bounds are structure-of-arrays over the W children so the
// test loads one field for all of them at once.
#pragma once

#include "core/bvh/layout/child_test.h"
#include "core/bvh/memory_bytes.h"
#include "core/bvh/node_ref.h"
#include "core/math/vec.h"

namespace hb {

/// AABB node (Section 3.2): "an AABB consumes 128 bytes (96 bytes for the
/// bounds and 32 bytes for the four child pointers)" (W = 4; 256 B for W = 8).
template <int W>
struct alignas(64) AABBNode {
  float lower_x[W];  ///< box minima, x, one per child
  float upper_x[W];
  float lower_y[W];
  float upper_y[W];
  float lower_z[W];
  float upper_z[W];  ///< (24·W B of bounds)
  NodeRef child[W];  ///< 8·W B

  /// The category memory accounting counts these nodes in.
  static constexpr uint64_t MemoryBytes::*kMemoryCategory = &MemoryBytes::aabb;

  Box3f box(int i) const { return {{lower_x[i], lower_y[i], lower_z[i]}, {upper_x[i], upper_y[i], upper_z[i]}}; }
  void set_box(int i, const Box3f& b) {
    lower_x[i] = b.lower.x; lower_y[i] = b.lower.y; lower_z[i] = b.lower.z;
    upper_x[i] = b.upper.x; upper_y[i] = b.upper.y; upper_z[i] = b.upper.z;
  }
};
using AABBNode4 = AABBNode<4>;
static_assert(sizeof(AABBNode4) == 128, "Padding issue? The paper's AABB node is 128 B");
static_assert(sizeof(AABBNode<8>) == 256);

template <int W>
ChildHits<W> intersect_children_scalar(const AABBNode<W>& n, const RayPrecomp& r, float tfar) {
  ChildHits<W> h;
  for (int i = 0; i < W; ++i)
    if (!n.child[i].is_empty() && detail::slab_box(r, n.box(i), tfar, h.entry[i])) h.mask |= 1 << i;
  return h;
}

/// intersect_children_scalar, the W children at once (the scalar test without AVX2).
template <int W>
[[gnu::always_inline]] inline ChildHits<W> intersect_children_simd(const AABBNode<W>& n, const RayPrecomp& r,
                                                                   float tfar) {
#if defined(__AVX2__)
  using V = Vf<W>;
  ChildHits<W> h;
  h.mask = detail::slab_boxes<W>(r, V::load(n.lower_x), V::load(n.upper_x), V::load(n.lower_y), V::load(n.upper_y),
                                 V::load(n.lower_z), V::load(n.upper_z), tfar, h.entry) &
           detail::live_children(n.child);
  return h;
#else
  return intersect_children_scalar(n, r, tfar);
#endif
}

}  // namespace hb

// Prefetch of pushed children: each is asked for as it is pushed, so its loads
// overlap the work before it is popped. Where a reference's node begins (for a
// leaf, its codes or references) comes from tables indexed by the reference's
// type, without a branch.
#pragma once

#include <cstdint>
#include <type_traits>

#include "core/bvh/bvh.h"
#include "core/bvh/leaf_boxes.h"

namespace hb::detail {

/// The references a leaf of the layout keeps: 32-bit with boxes, else 64-bit.
template <LeafLayout Leaf>
using LeafRefOf = std::conditional_t<Leaf != LeafLayout::refs, SegmentRef32, SegmentRef>;

template <int W, LeafLayout Leaf>
class NodePrefetch {
  static constexpr bool Boxes = Leaf != LeafLayout::refs;
  using LeafRef = LeafRefOf<Leaf>;

 public:
  explicit NodePrefetch(const BvhOf<W>& bvh)
      // Indexed by the reference's type (0 … 7; obb4 only in 8-wide hierarchies,
      // empty and the unused type never pushed).
      : base_{reinterpret_cast<const char*>(bvh.aabb_nodes.data()),
              reinterpret_cast<const char*>(bvh.obb_nodes.data()),
              reinterpret_cast<const char*>(bvh.quant_nodes.data()),
              Boxes ? reinterpret_cast<const char*>(bvh.leaf_boxes.data())
                    : reinterpret_cast<const char*>(bvh.leaf_refs.data()),
              nullptr,
              reinterpret_cast<const char*>(bvh.obb4_nodes.data()),
              reinterpret_cast<const char*>(bvh.framed_quant_nodes.data()),
              nullptr},
        // One line more the same way, for every type alike (so without a
        // branch): 192 bytes on, the last line of a 4-wide OBB node (past the
        // end of the smaller nodes, and at width 8 the line asked for below),
        // and a boxed leaf's first line of (32-bit) references. As addresses,
        // not pointers: a type without nodes has no array to offset.
        more_{uintptr_t(base_[0]) + 192, uintptr_t(base_[1]) + 192, uintptr_t(base_[2]) + 192,
              uintptr_t(leaf_refs(bvh)) + (Boxes ? 0 : 192), 0, uintptr_t(base_[5]) + 192,
              uintptr_t(base_[6]) + 192, 0} {}

  /// The leaf references of the layout.
  static const LeafRef* leaf_refs(const BvhOf<W>& bvh) {
    if constexpr (Boxes) return bvh.leaf_refs32.data();
    else return bvh.leaf_refs.data();
  }

  [[gnu::always_inline]] void operator()(NodeRef c) const {
    const unsigned t = unsigned(c.bits & 7u);  // empty children are never pushed
    const char* p = base_[t] + (c.bits >> kShift[t]) * kStride[t];
    __builtin_prefetch(p);
    __builtin_prefetch(p + 64);
    __builtin_prefetch(p + 128);
    __builtin_prefetch(reinterpret_cast<const void*>(more_[t] + (c.bits >> kShift[t]) * kStrideMore[t]));
    // An 8-wide AABB node spans 4 lines (a boxed leaf of 16 its codes 5); the
    // rest of an 8-wide OBB node's 7 come on demand.
    if constexpr (W == 8) __builtin_prefetch(p + 192);
  }

 private:
  static constexpr unsigned kCodeBytes = leaf_code_bytes(Leaf);
  static constexpr unsigned kShift[8] = {3, 3, 3, 7, 3, 3, 3, 3};
  static constexpr unsigned kStride[8] = {sizeof(AABBNode<W>), sizeof(OBBNode<W>), sizeof(QuantNode<W>),
                                          Boxes ? kCodeBytes : unsigned(sizeof(SegmentRef)), 0,
                                          sizeof(OBBNode<4>), sizeof(FramedQuantNode<W>), 0};
  static constexpr unsigned kStrideMore[8] = {kStride[0], kStride[1], kStride[2], unsigned(sizeof(LeafRef)),
                                              0, kStride[5], kStride[6], 0};
  const char* const base_[8];
  const uintptr_t more_[8];
};

}  // namespace hb::detail

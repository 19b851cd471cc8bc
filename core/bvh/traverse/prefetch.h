// Prefetch of pushed children: each is asked for as it is pushed, so its loads
// overlap the work before it is popped. Where a reference's node begins (for a
// leaf, its codes or references) comes from tables indexed by the reference's
// type, without a branch.
#pragma once

#include <cstdint>

#include "core/bvh/bvh.h"
#include "core/bvh/leaf_boxes.h"

namespace hb::detail {

template <int W, LeafLayout Leaf>
class NodePrefetch {
  static constexpr bool Boxes = Leaf != LeafLayout::refs;

 public:
  explicit NodePrefetch(const BvhOf<W>& bvh)
      // Indexed by the reference's type (0 … 7; obb4 only in 8-wide hierarchies,
      // empty and the unused type never pushed).
      : base_{reinterpret_cast<const char*>(bvh.aabb_nodes.data()),
              bvh.quant_obb_nodes.empty() ? reinterpret_cast<const char*>(bvh.obb_nodes.data())
                                          : reinterpret_cast<const char*>(bvh.quant_obb_nodes.data()),
              reinterpret_cast<const char*>(bvh.quant_nodes.data()),
              Boxes ? reinterpret_cast<const char*>(bvh.leaf_records.data())
                    : reinterpret_cast<const char*>(bvh.leaf_refs.data()),
              nullptr,
              reinterpret_cast<const char*>(bvh.obb4_nodes.data()),
              reinterpret_cast<const char*>(bvh.framed_quant_nodes.data()),
              nullptr},
        stride_{kStride[0], bvh.quant_obb_nodes.empty() ? kStride[1] : unsigned(sizeof(QuantOBBNode<W>)),
                kStride[2], kStride[3], kStride[4], kStride[5], kStride[6], kStride[7]} {}

  [[gnu::always_inline]] void operator()(NodeRef c) const {
    const unsigned t = unsigned(c.bits & 7u);  // empty children are never pushed
    const char* p = base_[t] + (c.bits >> kShift[t]) * stride_[t];
    __builtin_prefetch(p);
    __builtin_prefetch(p + 64);
    __builtin_prefetch(p + 128);
    __builtin_prefetch(p + kMore[t]);
    // An 8-wide AABB node spans 4 lines (a boxed leaf's record of 16 up to
    // 6); the rest of an 8-wide OBB node's 7 come on demand.
    if constexpr (W == 8) __builtin_prefetch(p + 192);
  }

 private:
  static constexpr unsigned kRecordBytes = leaf_record_bytes(Leaf);
  static constexpr unsigned kShift[8] = {3, 3, 3, 7, 3, 3, 3, 3};
  static constexpr unsigned kStride[8] = {sizeof(AABBNode<W>), sizeof(OBBNode<W>), sizeof(QuantNode<W>),
                                          Boxes ? kRecordBytes : unsigned(sizeof(SegmentRef)), 0,
                                          sizeof(OBBNode<4>), sizeof(FramedQuantNode<W>), 0};
  // One line more, the same way for every type (so without a branch): 192
  // bytes on, the last line of a 4-wide OBB node (past the end of the smaller
  // nodes, and at width 8 the line asked for above); at width 8 a boxed
  // leaf's fifth line instead.
  static constexpr unsigned kMore[8] = {192, 192, 192, Boxes && W == 8 ? 256u : 192u, 0, 192, 192, 0};
  const char* const base_[8];
  /// kStride, with the quantized OBB nodes' size where the hierarchy has them
  /// (made once for a run of rays, with TraversalContext).
  const unsigned stride_[8];
};

}  // namespace hb::detail

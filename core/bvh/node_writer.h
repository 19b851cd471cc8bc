// Node layouts: turn a BuildTree into the arrays traversal reads. One writer,
// two settings: full precision (AABB and OBB nodes as the builder chose them),
// or quantized (Section 3.3, Algorithm 2: AABB nodes whose own box is axis
// aligned become 56-byte quantized nodes); and our extensions beside them
// (LayoutConfig): quantized nodes with their own frame, OBB nodes quantized
// in one rotation, boxes for every leaf segment.
#pragma once

#include "core/bvh/build_tree.h"
#include "core/bvh/bvh.h"

namespace hb {

struct LayoutConfig {
  /// Store AABB nodes whose parent is an AABB node quantized (Algorithm 2).
  bool quantize = false;
  /// Quantized nodes keep their own frame (FramedQuantNode, our extension)
  /// instead of the parent's box (the paper's); only with `quantize`.
  bool framed_quant = false;
  /// Write OBB nodes as quantized OBB nodes (QuantOBBNode, our extension):
  /// one rotation for all children, chosen among theirs, and 8-bit boxes in it.
  bool quant_obb = false;
  /// Give every segment a box in its leaf's frame (leaf_boxes.h), our
  /// extension; the paper's leaves hold references only.
  LeafLayout leaf = LeafLayout::refs;
};

/// Writes the nodes depth first from the root, children in order, so the
/// arrays depend only on the tree; then the curves, copied in the order the
/// leaves first reach them (Bvh::curve_ids keeps their model indices).
/// W is the tree's width: every node has at most W children.
template <int W>
BvhOf<W> write_nodes(const BuildTree& tree, std::shared_ptr<const std::vector<Curve>> curves, unsigned levels,
                     const LayoutConfig& layout);

/// The affine map of an OBB onto the unit box, as OBB nodes store it, with
/// zero extents widened so the map stays invertible.
void obb_to_unit_box(const OrientedBox& obb, float m[3][4]);

}  // namespace hb

// A finished hierarchy as traversal reads it: one array per node layout, the
// leaf array of segment references and its own copy of the curves, stored in
// the order the leaves first reach them (so a leaf's curves lie together in
// memory) with each one's index in the model. Its memory figures are the sizes
// of exactly these arrays.
#pragma once

#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include "core/bvh/layout/aabb_node.h"
#include "core/bvh/layout/obb_node.h"
#include "core/bvh/layout/quant_obb_node.h"
#include "core/bvh/layout/quant_node.h"
#include "core/bvh/memory_bytes.h"
#include "core/curve/bezier.h"
#include "core/curve/segment.h"

namespace hb {

/// What a leaf holds beside its segment references (leaf_boxes.h): nothing
/// (the paper's leaves), an 8-bit box per segment in the leaf's frame, or an
/// oriented box per segment, its rotation coded as two rows of 8 bits
/// (obbs) or as the segment's axis alone, two 12-bit coordinates from which
/// the other rows follow (axis_obbs), with 16-bit bounds. Our extensions.
enum class LeafLayout : uint8_t { refs, boxes, obbs, axis_obbs };
/// Bytes per segment reference of a leaf layout's codes.
inline constexpr unsigned leaf_code_bytes(LeafLayout l) {
  switch (l) {
    case LeafLayout::boxes: return 6;
    case LeafLayout::obbs: return 18;
    case LeafLayout::axis_obbs: return 15;
    default: return 0;
  }
}
static_assert(leaf_code_bytes(LeafLayout::boxes) == 6 && leaf_code_bytes(LeafLayout::obbs) == 18 &&
              leaf_code_bytes(LeafLayout::axis_obbs) == 15 && leaf_code_bytes(LeafLayout::refs) == 0);
/// Bytes per segment reference of a boxed leaf's record: the reference itself
/// in 32 bits and its code (0 for the paper's leaves, which keep only
/// references, in their own array).
inline constexpr unsigned leaf_record_bytes(LeafLayout l) {
  return l == LeafLayout::refs ? 0 : leaf_code_bytes(l) + unsigned(sizeof(SegmentRef32));
}
/// Where boxed leaf `leaf`'s record begins in BvhOf::leaf_records (its
/// references), and where its codes begin, after them.
inline constexpr uint64_t leaf_record_offset(LeafLayout l, NodeRef leaf) {
  return uint64_t(leaf_record_bytes(l)) * leaf.leaf_first();
}
inline constexpr uint64_t leaf_codes_offset(LeafLayout l, NodeRef leaf) {
  return leaf_record_offset(l, leaf) + sizeof(SegmentRef32) * leaf.leaf_count();
}
/// Whether a leaf layout's boxes are oriented (its test takes the ray's
/// direction in the grid, not its inverse).
inline constexpr bool oriented_leaf(LeafLayout l) { return l == LeafLayout::obbs || l == LeafLayout::axis_obbs; }

/// References past a leaf's own that traversal may read in the paper's
/// leaves: it asks for the curves of 4, 8 or 16 references from a leaf's
/// first, whatever the leaf's count (leaf_test.h), so up to 15 past the last
/// leaf's first.
inline constexpr unsigned kLeafRefPadding = 15;
/// Bytes past a leaf's codes that the 8-wide box tests may read: into the
/// next leaf's record, and past the last into this padding of
/// BvhOf::leaf_records.
inline constexpr unsigned kLeafCodePadding = 16;

/// A hierarchy of W-wide nodes: 4 is the paper's, 8 our extension.
template <int W>
struct BvhOf {
  static constexpr int kWidth = W;
  std::vector<AABBNode<W>> aabb_nodes;
  std::vector<OBBNode<W>> obb_nodes;
  /// 8-wide only: the OBB nodes of at most four children, at half the size
  /// (NodeType::obb4); a W = 4 hierarchy keeps this empty.
  std::vector<OBBNode<4>> obb4_nodes;
  std::vector<QuantNode<W>> quant_nodes;
  /// Quantized nodes with their own frames (NodeType::quant_framed), in a
  /// hierarchy written with LayoutConfig::framed_quant instead of quant_nodes.
  std::vector<FramedQuantNode<W>> framed_quant_nodes;
  /// Quantized OBB nodes, in a hierarchy written with LayoutConfig::quant_obb
  /// instead of obb_nodes and obb4_nodes: there NodeType::obb names these.
  std::vector<QuantOBBNode<W>> quant_obb_nodes;
  /// The paper's leaves: their references (curve fields index `curves`),
  /// then kLeafRefPadding copies of the last one, which traversal's prefetch
  /// reads. Empty for boxed leaves.
  std::vector<SegmentRef> leaf_refs;
  LeafLayout leaf_layout = LeafLayout::refs;
  /// Boxed leaves only (leaf_boxes.h): each leaf's record, at
  /// leaf_record_bytes × leaf_first, its 32-bit references and then its codes
  /// (leaf_code_bytes per reference, structure of arrays), so that a leaf's
  /// visit reads one run of lines, the references (which its curve prefetch
  /// needs) first; kLeafCodePadding bytes of padding at the end. Empty for
  /// the paper's leaves.
  std::vector<uint8_t> leaf_records;
  std::shared_ptr<const std::vector<Curve>> curves;
  /// curve_ids[i]: the model's index of curves[i], which hits report.
  std::vector<uint32_t> curve_ids;
  NodeRef root;
  Box3f root_box;        ///< world bounds of everything (the root's own box)
  unsigned levels = 3;   ///< L: a curve is tested as 2^L line pieces
  /// The most references of any leaf (0 without leaves): traversal asks for
  /// this many curves of every leaf, a loop of fixed count.
  unsigned largest_leaf = 0;

  MemoryBytes memory() const {
    MemoryBytes m;
    add_nodes<AABBNode<W>>(m, aabb_nodes.size());
    add_nodes<QuantNode<W>>(m, quant_nodes.size());
    add_nodes<FramedQuantNode<W>>(m, framed_quant_nodes.size());
    add_nodes<OBBNode<W>>(m, obb_nodes.size());
    add_nodes<OBBNode<4>>(m, obb4_nodes.size());
    add_nodes<QuantOBBNode<W>>(m, quant_obb_nodes.size());
    m.leaf = leaf_refs.size() * sizeof(SegmentRef) + leaf_records.size();
    m.curves = (curves ? curves->size() * sizeof(Curve) : 0) + curve_ids.capacity() * sizeof(uint32_t);
    return m;
  }
  /// Reference k of leaf `leaf`, whichever array and width it is stored in.
  SegmentRef leaf_ref(NodeRef leaf, unsigned k) const {
    if (leaf_records.empty()) return leaf_refs[leaf.leaf_first() + k];
    SegmentRef32 r;
    std::memcpy(&r, leaf_records.data() + leaf_record_offset(leaf_layout, leaf) + sizeof r * k, sizeof r);
    return r.ref();
  }
  /// Segment references the leaves hold, padding not counted.
  uint64_t leaf_ref_count() const {
    if (!leaf_records.empty()) return (leaf_records.size() - kLeafCodePadding) / leaf_record_bytes(leaf_layout);
    return leaf_refs.empty() ? 0 : leaf_refs.size() - kLeafRefPadding;
  }
  /// The model's index of curve i of `curves`.
  uint32_t model_curve(uint32_t i) const { return curve_ids[i]; }
  /// Backs every array traversal reads with huge pages where the kernel
  /// grants them (huge_pages.h); returns the bytes granted.
  size_t use_huge_pages() const;
  /// FNV-1a over the node arrays, the leaf array, the curve order and the root
  /// reference: the same hash means the same tree, byte for byte.
  uint64_t hash() const;
};
using Bvh = BvhOf<4>;
using Bvh8 = BvhOf<8>;
extern template struct BvhOf<4>;
extern template struct BvhOf<8>;

}  // namespace hb

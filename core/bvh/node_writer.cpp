#include "core/bvh/node_writer.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <limits>
#include <string>

#include "core/bvh/build_prim.h"
#include "core/bvh/leaf_boxes.h"
#include "core/error.h"

namespace hb {

void obb_to_unit_box(const OrientedBox& obb, float m[3][4]) {
  const Vec3f axes[3] = {obb.frame.vx, obb.frame.vy, obb.frame.vz};
  const Vec3f lo = obb.box.lower, scale = unit_scale(obb.box);
  for (int r = 0; r < 3; ++r) {
    const float inv = scale[r];
    m[r][0] = axes[r].x * inv;
    m[r][1] = axes[r].y * inv;
    m[r][2] = axes[r].z * inv;
    m[r][3] = -lo[r] * inv;
  }
}

namespace {

/// A box in a quantized OBB node's frame widened by 2^-18 of its extent and
/// largest coordinate: room for the rounding of the maps into the frame, the
/// ray's rotation among them.
Box3f with_rotation_margin(Box3f out) {
  const float margin = (out.largest_magnitude() + max_component(out.extent())) * 0x1p-18f;
  out.lower = out.lower - Vec3f{margin, margin, margin};
  out.upper = out.upper + Vec3f{margin, margin, margin};
  return out;
}

/// The bounds in frame `f` of OBB b's corners, as a quantized OBB node's
/// rotation takes them there, with the margin.
Box3f obb_bounds_in(const Frame& f, const OrientedBox& b) {
  float m[3][3];
  rotation_of(f, m);
  Box3f out;
  for (int c = 0; c < 8; ++c) {
    const Vec3f corner{(c & 1 ? b.box.upper : b.box.lower).x, (c & 2 ? b.box.upper : b.box.lower).y,
                       (c & 4 ? b.box.upper : b.box.lower).z};
    out.extend(rotate_into(m, b.frame.to_world(corner)));
  }
  return with_rotation_margin(out);
}

Box3f intersection(const Box3f& a, const Box3f& b) { return {max(a.lower, b.lower), min(a.upper, b.upper)}; }

template <int W>
class Writer {
 public:
  /// Boxed leaves are also listed in `boxed_leaves`, whose records still
  /// want their references.
  Writer(const BuildTree& tree, const std::vector<Curve>& curves, const LayoutConfig& layout, BvhOf<W>& bvh,
         std::vector<NodeRef>& boxed_leaves)
      : tree_(tree), curves_(curves), layout_(layout), bvh_(bvh), boxed_leaves_(boxed_leaves) {}

  /// Algorithm 2 (COMPRESS). The recursive call there passes
  /// `node.usesAABB == true` as parentUsesOBB; the text and Figure 3 say the
  /// children of an OBB node stay at full precision, i.e. the flag must be
  /// "this node uses OBBs". We follow the text. `own_box` is the node's own
  /// box as its parent stores it (decoded, when the parent is quantized): the
  /// frame its quantized children are coded in. A child of an OBB node also
  /// gets its OBB (`own_obb`), the frame of its segments' boxes if it is a
  /// boxed leaf; any other leaf's frame is `own_box`.
  NodeRef write(const BuildChild& c, bool parent_uses_obb, const Box3f& own_box, const OrientedBox* own_obb = nullptr) {
    if (c.leaf) return write_leaf(c, own_obb ? *own_obb : OrientedBox{Frame{}, own_box});
    const BuildNode& n = tree_.nodes[c.index];
    if (n.child_count > W)
      throw Error("a node of " + std::to_string(n.child_count) + " children in a " + std::to_string(W) + "-wide layout");
    if (n.oriented && layout_.quant_obb) return write_quant_obb(n);
    if constexpr (W == 8)
      if (n.oriented && n.child_count <= 4) return write_obb<4>(n, bvh_.obb4_nodes, NodeType::obb4);
    if (n.oriented) return write_obb<W>(n, bvh_.obb_nodes, NodeType::obb);
    if (layout_.quantize && !parent_uses_obb && layout_.framed_quant) return write_framed_quant(n);
    if (layout_.quantize && !parent_uses_obb) {
      uint64_t id = bvh_.quant_nodes.size();
      bvh_.quant_nodes.emplace_back();
      QuantNode<W> node{};
      Vec3f step{quant_step(own_box.lower.x, own_box.upper.x), quant_step(own_box.lower.y, own_box.upper.y),
                 quant_step(own_box.lower.z, own_box.upper.z)};
      for (int i = 0; i < W; ++i) {
        if (i >= n.child_count) {
          node.lower_x[i] = node.lower_y[i] = node.lower_z[i] = 255;
          node.upper_x[i] = node.upper_y[i] = node.upper_z[i] = 0;
          node.child[i] = NodeRef{};
          continue;
        }
        const BuildChild& c = tree_.child(n, i);
        const Box3f& b = c.aabb;
        node.lower_x[i] = encode_lower(own_box.lower.x, step.x, b.lower.x);
        node.lower_y[i] = encode_lower(own_box.lower.y, step.y, b.lower.y);
        node.lower_z[i] = encode_lower(own_box.lower.z, step.z, b.lower.z);
        node.upper_x[i] = encode_upper(own_box.upper.x, step.x, b.upper.x);
        node.upper_y[i] = encode_upper(own_box.upper.y, step.y, b.upper.y);
        node.upper_z[i] = encode_upper(own_box.upper.z, step.z, b.upper.z);
        // The child's frame is its box as traversal will decode it.
        node.child[i] = write(c, false, decode_child_box(node, i, own_box));
      }
      bvh_.quant_nodes[id] = node;
      return NodeRef::node(NodeType::quant, id);
    }
    uint64_t id = bvh_.aabb_nodes.size();
    bvh_.aabb_nodes.emplace_back();
    AABBNode<W> node{};
    for (int i = 0; i < W; ++i) {
      if (i < n.child_count) {
        const BuildChild& c = tree_.child(n, i);
        node.set_box(i, c.aabb);
        node.child[i] = write(c, false, c.aabb);
      } else {
        node.set_box(i, Box3f{});
        node.child[i] = NodeRef{};
      }
    }
    bvh_.aabb_nodes[id] = node;
    return NodeRef::node(NodeType::aabb, id);
  }

 private:
  /// An OBB node of N ≥ child_count slots, appended to `nodes`.
  template <int N>
  NodeRef write_obb(const BuildNode& n, std::vector<OBBNode<N>>& nodes, NodeType type) {
    const uint64_t id = nodes.size();
    nodes.emplace_back();
    OBBNode<N> node{};
    float m[3][4];
    for (int i = 0; i < N; ++i) {
      if (i < n.child_count) {
        obb_to_unit_box(tree_.obb(n, i), m);
      } else {  // empty slot: a box no ray reaches (it is also marked empty)
        for (auto& row : m) row[0] = row[1] = row[2] = 0.0f, row[3] = 2.0f;
      }
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 4; ++k) node.m[r][k][i] = m[r][k];
      if (i < n.child_count) {
        const BuildChild& c = tree_.child(n, i);
        node.child[i] = write(c, true, c.aabb, &tree_.obb(n, i));
      } else {
        node.child[i] = NodeRef{};
      }
    }
    nodes[id] = node;
    return NodeRef::node(type, id);
  }

  /// A framed quantized node's grid over the union of the first `count` of
  /// `boxes` (the live children's, in whatever frame the node tests them),
  /// and their codes in it; its references are left for the caller to write.
  static FramedQuantNode<W> framed_codes(int count, const std::array<Box3f, W>& boxes) {
    FramedQuantNode<W> node{};
    Box3f all;
    for (int i = 0; i < count; ++i) all.extend(boxes[i]);
    for (int a = 0; a < 3; ++a) node.start[a] = all.lower[a], node.step[a] = framed_step(all.lower[a], all.upper[a]);
    uint8_t* lower[3] = {node.q.lower_x, node.q.lower_y, node.q.lower_z};
    uint8_t* upper[3] = {node.q.upper_x, node.q.upper_y, node.q.upper_z};
    for (int i = 0; i < W; ++i) {
      if (i >= count) {  // empty slot: lower above upper, no child
        for (int a = 0; a < 3; ++a) lower[a][i] = 255, upper[a][i] = 0;
        node.q.child[i] = NodeRef{};
        continue;
      }
      for (int a = 0; a < 3; ++a) {
        lower[a][i] = encode_lower(node.start[a], node.step[a], boxes[i].lower[a]);
        upper[a][i] = encode_framed_upper(node.start[a], node.step[a], boxes[i].upper[a]);
      }
    }
    return node;
  }

  /// A quantized node with its own frame: the grid over the union of its
  /// children's boxes, each child coded in it and written with its box as decoded.
  NodeRef write_framed_quant(const BuildNode& n) {
    const uint64_t id = bvh_.framed_quant_nodes.size();
    bvh_.framed_quant_nodes.emplace_back();
    std::array<Box3f, W> boxes;
    for (int i = 0; i < n.child_count; ++i) boxes[i] = tree_.child(n, i).aabb;
    FramedQuantNode<W> node = framed_codes(n.child_count, boxes);
    for (int i = 0; i < n.child_count; ++i) node.q.child[i] = write(tree_.child(n, i), false, decode_child_box(node, i));
    bvh_.framed_quant_nodes[id] = node;
    return NodeRef::node(NodeType::quant_framed, id);
  }

  /// A quantized OBB node: of the world's frame and its children's OBB
  /// frames, the one in which their boxes cost least (area times
  /// primitives, as the SAH weighs them), a framed node's codes in it, and
  /// each child written with its decoded box in that frame (a boxed leaf's
  /// frame). A child of up to kExactBoundsBelow primitives is bounded by its
  /// segments, a larger one by the corners of its OBB and of its world box
  /// (where those bounds meet): a pass over the primitives only near the leaves.
  NodeRef write_quant_obb(const BuildNode& n) {
    const uint64_t id = bvh_.quant_obb_nodes.size();
    bvh_.quant_obb_nodes.emplace_back();
    auto box_in = [&](const Frame& f, int i) {
      const BuildChild& c = tree_.child(n, i);
      if (c.count <= kExactBoundsBelow) {
        Box3f own;
        const uint32_t first = first_prim(c);
        for (uint32_t k = 0; k < c.count; ++k) {
          const SegmentRef r = tree_.prims[first + k];
          own.extend(segment_bounds_in(curves_[r.curve()], r, f));
        }
        return with_rotation_margin(own);
      }
      return intersection(obb_bounds_in(f, tree_.obb(n, i)), obb_bounds_in(f, OrientedBox{Frame{}, c.aabb}));
    };
    Frame best_frame;
    std::array<Box3f, W> boxes;
    float best = std::numeric_limits<float>::infinity();
    auto consider = [&](const Frame& f) {
      std::array<Box3f, W> b;
      float cost = 0.0f;
      for (int i = 0; i < n.child_count; ++i)
        if (const BuildChild& c = tree_.child(n, i); c.count > 0) {
          b[i] = box_in(f, i);
          cost += b[i].half_area() * float(c.count);
        }
      if (cost < best) best = cost, best_frame = f, boxes = b;
    };
    consider(Frame{});
    for (int i = 0; i < n.child_count; ++i) consider(tree_.obb(n, i).frame);
    QuantOBBNode<W> node{};
    node.q = framed_codes(n.child_count, boxes);
    rotation_of(best_frame, node.rot);
    for (int i = 0; i < n.child_count; ++i) {
      const OrientedBox frame{best_frame, decode_child_box(node, i)};
      node.q.q.child[i] = write(tree_.child(n, i), true, tree_.child(n, i).aabb, &frame);
    }
    bvh_.quant_obb_nodes[id] = node;
    return NodeRef::node(NodeType::obb, id);
  }

  /// Children of fewer primitives get the bounds of their segments in a
  /// quantized OBB node's frame, larger ones those of their boxes' corners.
  static constexpr uint32_t kExactBoundsBelow = 256;
  /// The first primitive below child c (a subtree's are one run of tree_.prims).
  uint32_t first_prim(BuildChild c) const {
    while (!c.leaf) c = tree_.child(tree_.nodes[c.index], 0);
    return c.index;
  }

  const BuildTree& tree_;
  const std::vector<Curve>& curves_;
  const LayoutConfig& layout_;
  BvhOf<W>& bvh_;
  std::vector<NodeRef>& boxed_leaves_;

  NodeRef write_leaf(const BuildChild& c, const OrientedBox& frame) {
    if (c.count == 0) return NodeRef{};
    uint64_t first = bvh_.leaf_refs.size();
    for (uint32_t i = 0; i < c.count; ++i) bvh_.leaf_refs.push_back(tree_.prims[c.index + i]);
    bvh_.largest_leaf = std::max(bvh_.largest_leaf, unsigned(c.count));
    const NodeRef leaf = NodeRef::leaf(first, c.count);
    if (layout_.leaf != LeafLayout::refs) {
      // Coded while the references still name the model's curves; the
      // references go in front of them once the curves are in leaf order.
      const unsigned bytes = leaf_record_bytes(layout_.leaf);
      bvh_.leaf_records.resize(bytes * (first + c.count));
      const auto refs = std::span(bvh_.leaf_refs).subspan(first, c.count);
      uint8_t* out = bvh_.leaf_records.data() + leaf_codes_offset(layout_.leaf, leaf);
      if (layout_.leaf == LeafLayout::boxes) encode_leaf_boxes(curves_, refs, frame, out);
      else if (layout_.leaf == LeafLayout::axis_obbs) encode_leaf_axis_obbs(curves_, refs, frame, out);
      else encode_leaf_obbs(curves_, refs, frame, out);
      boxed_leaves_.push_back(leaf);
    }
    return leaf;
  }
};

/// Replaces bvh.curves by a copy in the order the leaves first reach each
/// curve and points the leaf references at it: a leaf's curves, and those of
/// leaves near it in the tree, then lie together in memory. Every curve has at
/// least one segment, so the copy holds all of them.
template <int W>
void store_curves_in_leaf_order(BvhOf<W>& bvh) {
  const std::vector<Curve>& model = *bvh.curves;
  constexpr uint32_t kUnplaced = ~0u;
  std::vector<uint32_t> place(model.size(), kUnplaced);
  auto copy = std::make_shared<std::vector<Curve>>();
  copy->reserve(model.size());
  bvh.curve_ids.reserve(model.size());
  for (SegmentRef& r : bvh.leaf_refs) {
    const uint64_t c = r.curve();
    if (place[c] == kUnplaced) {
      place[c] = uint32_t(copy->size());
      copy->push_back(model[c]);
      bvh.curve_ids.push_back(uint32_t(c));
    }
    r = r.with_curve(place[c]);
  }
  bvh.curves = std::move(copy);
}

}  // namespace

template <int W>
BvhOf<W> write_nodes(const BuildTree& tree, std::shared_ptr<const std::vector<Curve>> curves, unsigned levels,
                     const LayoutConfig& layout) {
  BvhOf<W> bvh;
  bvh.curves = std::move(curves);
  bvh.levels = levels;
  bvh.root_box = tree.root.aabb;
  bvh.leaf_refs.reserve(tree.prims.size() + kLeafRefPadding);
  // The root has no parent box to be quantized in: it is written as if its
  // parent used an OBB, i.e. at full precision.
  std::vector<NodeRef> boxed_leaves;
  bvh.root = Writer<W>(tree, *bvh.curves, layout, bvh, boxed_leaves).write(tree.root, true, tree.root.aabb);
  bvh.leaf_layout = layout.leaf;
  const bool boxed = layout.leaf != LeafLayout::refs;
  // The 8-wide box tests read up to 14 bytes past a leaf's codes.
  if (boxed) bvh.leaf_records.resize(bvh.leaf_records.size() + kLeafCodePadding, 0);
  // Traversal's curve prefetch reads up to 15 references past a leaf's first
  // (kLeafRefPadding); a boxed leaf's reads only its own.
  if (!bvh.leaf_refs.empty() && !boxed) bvh.leaf_refs.resize(bvh.leaf_refs.size() + kLeafRefPadding, bvh.leaf_refs.back());
  // Memory figures are array sizes: make them the allocations too.
  bvh.aabb_nodes.shrink_to_fit();
  bvh.obb_nodes.shrink_to_fit();
  bvh.obb4_nodes.shrink_to_fit();
  bvh.quant_nodes.shrink_to_fit();
  bvh.framed_quant_nodes.shrink_to_fit();
  bvh.quant_obb_nodes.shrink_to_fit();
  bvh.leaf_refs.shrink_to_fit();
  bvh.leaf_records.shrink_to_fit();
  store_curves_in_leaf_order(bvh);
  if (boxed) {
    // Boxed leaves keep their references in 32 bits: half the bytes a leaf visit reads for them.
    if (bvh.curves->size() > SegmentRef32::kCurveLimit)
      throw Error("boxed leaves store 32-bit segment references, for at most " +
                  std::to_string(SegmentRef32::kCurveLimit) + " curves; this model has " +
                  std::to_string(bvh.curves->size()));
    for (NodeRef leaf : boxed_leaves)
      for (unsigned k = 0; k < leaf.leaf_count(); ++k) {
        const SegmentRef32 r = SegmentRef32::from(bvh.leaf_refs[leaf.leaf_first() + k]);
        std::memcpy(bvh.leaf_records.data() + leaf_record_offset(layout.leaf, leaf) + sizeof r * k, &r, sizeof r);
      }
    std::vector<SegmentRef>().swap(bvh.leaf_refs);  // its allocation freed, not only emptied
  }
  bvh.use_huge_pages();
  return bvh;
}

template Bvh write_nodes<4>(const BuildTree&, std::shared_ptr<const std::vector<Curve>>, unsigned, const LayoutConfig&);
template Bvh8 write_nodes<8>(const BuildTree&, std::shared_ptr<const std::vector<Curve>>, unsigned, const LayoutConfig&);

}  // namespace hb

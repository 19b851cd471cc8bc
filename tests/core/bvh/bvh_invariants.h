// Checks every invariant a built hierarchy must hold, walking the arrays
// exactly as traversal reads them. Used by the variant tests for every variant.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/bvh/bvh.h"
#include "core/bvh/node_writer.h"
#include "core/bvh/split_policy.h"

namespace hb::test {

struct InvariantReport {
  std::vector<uint64_t> leaf_prims;  ///< every SegmentRef.bits found in leaves, with the model's curve index
  int most_children = 0;             ///< the most live children of any inner node
  unsigned largest_leaf = 0;         ///< the most references of any leaf
  std::vector<std::string> errors;
};

template <int W>
class BvhChecker {
 public:
  BvhChecker(const BvhOf<W>& bvh, ObbPlacement obb, bool quantized, unsigned leaf_size)
      : bvh_(bvh), obb_(obb), quantized_(quantized), leaf_size_(leaf_size) {}

  InvariantReport run() {
    walk(bvh_.root, /*parent_obb=*/true, bvh_.root_box, nullptr, -1, 0);
    return std::move(rep_);
  }

 private:
  const BvhOf<W>& bvh_;
  ObbPlacement obb_;
  bool quantized_;
  unsigned leaf_size_;
  InvariantReport rep_;

  void fail(const std::string& e) {
    if (rep_.errors.size() < 20) rep_.errors.push_back(e);
  }
  Curve prim_curve(SegmentRef r) const { return segment_curve((*bvh_.curves)[r.curve()], r); }

  /// All primitives below ref.
  void collect(NodeRef ref, std::vector<SegmentRef>& out) const {
    switch (ref.type()) {
      case NodeType::leaf:
        for (unsigned k = 0; k < ref.leaf_count(); ++k) out.push_back(bvh_.leaf_ref(ref, k));
        return;
      case NodeType::aabb:
        for (NodeRef c : bvh_.aabb_nodes[ref.index()].child) collect(c, out);
        return;
      case NodeType::quant:
        for (NodeRef c : bvh_.quant_nodes[ref.index()].child) collect(c, out);
        return;
      case NodeType::quant_framed:
        for (NodeRef c : bvh_.framed_quant_nodes[ref.index()].q.child) collect(c, out);
        return;
      case NodeType::obb:
        if (!bvh_.quant_obb_nodes.empty()) {
          for (NodeRef c : bvh_.quant_obb_nodes[ref.index()].q.q.child) collect(c, out);
          return;
        }
        for (NodeRef c : bvh_.obb_nodes[ref.index()].child) collect(c, out);
        return;
      case NodeType::obb4:
        for (NodeRef c : bvh_.obb4_nodes[ref.index()].child) collect(c, out);
        return;
      case NodeType::empty:
        return;
    }
  }

  Box3f true_box(NodeRef ref) const {
    std::vector<SegmentRef> prims;
    collect(ref, prims);
    Box3f b;
    for (SegmentRef r : prims) b.extend(bounds(prim_curve(r)));
    return b;
  }

  template <int N>
  void check_in_obb(NodeRef child, const OBBNode<N>& n, int i) {
    std::vector<SegmentRef> prims;
    collect(child, prims);
    for (SegmentRef r : prims) {
      Curve c = prim_curve(r);
      for (const Vec4f& p : c.cp) {
        for (int k = 0; k < 3; ++k) {
          float row_len = std::sqrt(n.m[k][0][i] * n.m[k][0][i] + n.m[k][1][i] * n.m[k][1][i] + n.m[k][2][i] * n.m[k][2][i]);
          float q = n.m[k][0][i] * p.x + n.m[k][1][i] * p.y + n.m[k][2][i] * p.z + n.m[k][3][i];
          float rr = p.w * row_len;
          if (q - rr < -1e-4f || q + rr > 1.0f + 1e-4f)
            fail("OBB child does not hold curve " + std::to_string(r.curve()) + " (axis " + std::to_string(k) +
                 ": " + std::to_string(q - rr) + " .. " + std::to_string(q + rr) + ")");
        }
      }
    }
  }

  /// Child i's primitives in its decoded box in the node's frame: every
  /// control point, with its radius along each of the frame's (unit) axes,
  /// up to rounding.
  void check_in_quant_obb(NodeRef child, const QuantOBBNode<W>& n, int i) {
    const Box3f b = decode_child_box(n, i);
    const float scale = std::max(b.largest_magnitude(), max_component(b.extent()));
    std::vector<SegmentRef> prims;
    collect(child, prims);
    for (SegmentRef r : prims)
      for (const Vec4f& p : prim_curve(r).cp) {
        const Vec3f q = rotate_into(n.rot, p.xyz());
        for (int k = 0; k < 3; ++k)
          if (q[k] - p.w < b.lower[k] - 1e-5f * scale || q[k] + p.w > b.upper[k] + 1e-5f * scale)
            return fail("quantized OBB child does not hold curve " + std::to_string(r.curve()) + " (axis " +
                        std::to_string(k) + ")");
      }
  }

  void walk_quant_obb(const QuantOBBNode<W>& n, int depth) {
    count_children(n.q.q);
    if (obb_ == ObbPlacement::never) fail("OBB node where the policy allows none");
    if (n.unused != 0) fail("quantized OBB node with nonzero padding");
    for (int k = 0; k < 3; ++k) {
      const float len2 = n.rot[0][k] * n.rot[0][k] + n.rot[1][k] * n.rot[1][k] + n.rot[2][k] * n.rot[2][k];
      if (!(std::fabs(len2 - 1.0f) < 1e-4f)) fail("quantized OBB node whose frame has an axis not of unit length");
    }
    for (int a = 0; a < 3; ++a)
      if (!(n.q.step[a] >= 0.0f)) fail("quantized OBB node with a negative step");
    for (int i = 0; i < W; ++i) {
      const NodeRef c = n.q.q.child[i];
      if (obb_ == ObbPlacement::inner_only && !is_inner(c))
        fail("OBB node with a leaf or empty child under the inner-only policy");
      if (c.is_empty()) continue;
      check_in_quant_obb(c, n, i);
      walk(c, true, Box3f{}, nullptr, i, depth + 1);
    }
  }

  bool is_inner(NodeRef r) const {
    return r.type() == NodeType::aabb || r.type() == NodeType::obb || r.type() == NodeType::obb4 ||
           r.type() == NodeType::quant;
  }

  template <class Node>
  void count_children(const Node& n) {
    rep_.most_children = std::max(rep_.most_children, live_children(n));
  }

  template <class Node>
  static int live_children(const Node& n) {
    int live = 0;
    for (NodeRef c : n.child) live += !c.is_empty();
    return live;
  }

  template <int N>
  void walk_obb(const OBBNode<N>& n, int depth) {
    count_children(n);
    if (obb_ == ObbPlacement::never) fail("OBB node where the policy allows none");
    // Inner-only nodes have all their slots' children inner (the empty ones
    // too count against it): every slot is checked.
    for (int i = 0; i < N; ++i) {
      if (obb_ == ObbPlacement::inner_only && !is_inner(n.child[i]))
        fail("OBB node with a leaf or empty child under the inner-only policy");
      if (n.child[i].is_empty()) continue;
      check_in_obb(n.child[i], n, i);
      walk(n.child[i], true, Box3f{}, nullptr, i, depth + 1);
    }
  }

  void walk(NodeRef ref, bool parent_obb, const Box3f& own_box, const void*, int, int depth) {
    if (depth > 200) return fail("depth beyond 200");
    switch (ref.type()) {
      case NodeType::empty:
        return;
      case NodeType::leaf:
        if (ref.leaf_count() > leaf_size_) fail("leaf of " + std::to_string(ref.leaf_count()) + " primitives");
        if (ref.leaf_count() > bvh_.largest_leaf)
          fail("leaf of " + std::to_string(ref.leaf_count()) + " references, beyond largest_leaf");
        // Traversal's prefetch reads 16 references from a paper's leaf's first
        // at most; a boxed leaf's record, its own.
        if (bvh_.leaf_records.empty() && ref.leaf_first() + 1 + kLeafRefPadding > bvh_.leaf_refs.size())
          fail("a leaf's prefetch would read past the references' padding");
        if (!bvh_.leaf_records.empty() &&
            leaf_record_bytes(bvh_.leaf_layout) * (ref.leaf_first() + ref.leaf_count()) + kLeafCodePadding >
                bvh_.leaf_records.size())
          fail("a leaf's record ends past the records' padding");
        rep_.largest_leaf = std::max(rep_.largest_leaf, ref.leaf_count());
        for (unsigned k = 0; k < ref.leaf_count(); ++k) {
          const SegmentRef r = bvh_.leaf_ref(ref, k);
          rep_.leaf_prims.push_back(r.with_curve(bvh_.model_curve(uint32_t(r.curve()))).bits);
        }
        return;
      case NodeType::aabb: {
        if (quantized_ && !parent_obb) fail("full-precision AABB node under an AABB parent in a quantized layout");
        const AABBNode<W>& n = bvh_.aabb_nodes[ref.index()];
        count_children(n);
        for (int i = 0; i < W; ++i) {
          if (n.child[i].is_empty()) continue;
          if (!n.box(i).contains(true_box(n.child[i]))) fail("AABB child box does not hold its primitives");
          walk(n.child[i], false, n.box(i), nullptr, i, depth + 1);
        }
        return;
      }
      case NodeType::quant: {
        if (!quantized_) fail("quantized node in a full-precision layout");
        if (parent_obb) fail("quantized node under an OBB node or at the root");
        const QuantNode<W>& n = bvh_.quant_nodes[ref.index()];
        count_children(n);
        for (int i = 0; i < W; ++i) {
          if (n.child[i].is_empty()) continue;
          Box3f b = decode_child_box(n, i, own_box);
          if (!b.contains(true_box(n.child[i]))) fail("decoded quantized box does not hold its child");
          if (!own_box.contains(b)) fail("decoded quantized box leaves its node's frame");
          walk(n.child[i], false, b, nullptr, i, depth + 1);
        }
        return;
      }
      case NodeType::quant_framed: {
        if (!quantized_) fail("quantized node in a full-precision layout");
        if (parent_obb) fail("quantized node under an OBB node or at the root");
        if (!bvh_.quant_nodes.empty()) fail("framed and unframed quantized nodes in one hierarchy");
        const FramedQuantNode<W>& n = bvh_.framed_quant_nodes[ref.index()];
        count_children(n.q);
        for (int a = 0; a < 3; ++a)
          if (!(n.step[a] >= 0.0f)) fail("framed quantized node with a negative step");
        for (int i = 0; i < W; ++i) {
          if (n.q.child[i].is_empty()) continue;
          Box3f b = decode_child_box(n, i);
          if (!b.contains(true_box(n.q.child[i]))) fail("decoded framed box does not hold its child");
          walk(n.q.child[i], false, b, nullptr, i, depth + 1);
        }
        return;
      }
      case NodeType::obb: {
        if (!bvh_.quant_obb_nodes.empty()) {
          if (!bvh_.obb_nodes.empty() || !bvh_.obb4_nodes.empty())
            fail("quantized and full OBB nodes in one hierarchy");
          return walk_quant_obb(bvh_.quant_obb_nodes[ref.index()], depth);
        }
        const OBBNode<W>& n = bvh_.obb_nodes[ref.index()];
        // An 8-wide hierarchy keeps the OBB nodes of up to four children as obb4.
        if (W == 8 && live_children(n) <= 4) fail("8-wide OBB node of four children or fewer (an obb4 node's)");
        walk_obb(n, depth);
        return;
      }
      case NodeType::obb4:
        if (W != 8) fail("obb4 node in a 4-wide hierarchy");
        walk_obb(bvh_.obb4_nodes[ref.index()], depth);
        return;
    }
  }
};

/// Every check, with every primitive of `expected` in exactly one leaf; for
/// an 8-wide hierarchy of more than a few nodes, some node with more than
/// four children (else the 8-wide code paths were never exercised).
template <int W>
::testing::AssertionResult holds_invariants(const BvhOf<W>& bvh, const std::vector<SegmentRef>& expected,
                                            ObbPlacement obb, bool quantized, unsigned leaf_size) {
  InvariantReport rep = BvhChecker<W>(bvh, obb, quantized, leaf_size).run();
  if (W > 4 && expected.size() > 64 * leaf_size && rep.most_children <= 4)
    rep.errors.push_back("no node of the " + std::to_string(W) + "-wide hierarchy has more than 4 children");
  std::vector<uint64_t> want;
  for (SegmentRef r : expected) want.push_back(r.bits);
  std::sort(want.begin(), want.end());
  std::sort(rep.leaf_prims.begin(), rep.leaf_prims.end());
  if (rep.largest_leaf != bvh.largest_leaf)
    rep.errors.push_back("largest_leaf is " + std::to_string(bvh.largest_leaf) + ", the largest leaf holds " +
                         std::to_string(rep.largest_leaf));
  if (want != rep.leaf_prims)
    rep.errors.push_back("leaves hold " + std::to_string(rep.leaf_prims.size()) + " references, expected each of " +
                         std::to_string(want.size()) + " exactly once");
  if (rep.errors.empty()) return ::testing::AssertionSuccess();
  auto f = ::testing::AssertionFailure();
  for (const std::string& e : rep.errors) f << e << "\n";
  return f;
}

/// Every leaf of the hierarchy (each is the child of one node, or the root),
/// in the order of its references in the leaf arrays.
template <int W>
std::vector<NodeRef> leaves_in_array_order(const BvhOf<W>& bvh) {
  std::vector<NodeRef> leaves;
  auto add = [&](const auto& nodes) {
    for (const auto& n : nodes)
      for (NodeRef c : n.child)
        if (c.type() == NodeType::leaf) leaves.push_back(c);
  };
  add(bvh.aabb_nodes);
  add(bvh.obb_nodes);
  add(bvh.obb4_nodes);
  add(bvh.quant_nodes);
  for (const auto& n : bvh.framed_quant_nodes)
    for (NodeRef c : n.q.child)
      if (c.type() == NodeType::leaf) leaves.push_back(c);
  for (const auto& n : bvh.quant_obb_nodes)
    for (NodeRef c : n.q.q.child)
      if (c.type() == NodeType::leaf) leaves.push_back(c);
  if (bvh.root.type() == NodeType::leaf) leaves.push_back(bvh.root);
  std::sort(leaves.begin(), leaves.end(), [](NodeRef a, NodeRef b) { return a.leaf_first() < b.leaf_first(); });
  return leaves;
}

}  // namespace hb::test

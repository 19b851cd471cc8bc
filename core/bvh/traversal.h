// Single-ray closest-hit traversal of every layout (Section 3.4): nearest
// child first, dispatch on the child reference's type, the stack carrying the
// frame some children need from their parent. The pieces are in traverse/:
// the stack and frames (stack.h), the node visits (node_visit.h), the leaf
// test of each leaf layout (leaf_test.h), the prefetch of pushed children
// (prefetch.h) and their order (child_order.h). Counting is a template flag
// of the same code, so the timed traversal pays nothing for it.
#pragma once

#include <algorithm>
#include <cassert>

#include "core/bvh/bvh.h"
#include "core/bvh/traverse/child_order.h"
#include "core/bvh/traverse/counters.h"
#include "core/bvh/traverse/leaf_test.h"
#include "core/bvh/traverse/node_visit.h"
#include "core/bvh/traverse/prefetch.h"
#include "core/bvh/traverse/stack.h"

namespace hb {

using detail::QuantFrames;

/// What fixes a hierarchy's traversal code beyond its width: where its
/// quantized nodes find their frame, and its leaves' layout.
struct TraversalLayout {
  QuantFrames quant = QuantFrames::none;
  LeafLayout leaf = LeafLayout::refs;
};

/// The layout of a built hierarchy: by which node arrays it has and its leaves.
template <int W>
TraversalLayout traversal_layout(const BvhOf<W>& bvh) {
  QuantFrames q = !bvh.quant_nodes.empty()          ? QuantFrames::parent
                  : !bvh.framed_quant_nodes.empty() ? QuantFrames::own
                                                    : QuantFrames::none;
  return {q, bvh.leaf_layout};
}

/// What traversal reads of a hierarchy besides its nodes (the prefetch's
/// tables, the leaf test's arrays, whether its OBB nodes are quantized),
/// made once for a run of rays (a variant's tile), not once a ray. `tests16`:
/// boxed leaves may take the 16-lane tests (where have_leaf_tests16()).
template <int W, bool Count, bool Simd, LeafLayout Leaf, bool Cull = true>
struct TraversalContext {
  const BvhOf<W>& bvh;
  detail::NodePrefetch<W, Leaf> prefetch_node;
  detail::LeafTest<Count, Simd, Leaf, W, Cull> visit_leaf;
  bool quant_obb;  ///< the same for every visit, so the branch on it is predicted

  explicit TraversalContext(const BvhOf<W>& b, bool tests16 = false)
      : bvh(b), prefetch_node(b), visit_leaf(b, tests16), quant_obb(!b.quant_obb_nodes.empty()) {}
};

/// Closest hit of one ray through a hierarchy of that layout (Quant, Leaf):
/// only the paper's quantized nodes and boxed leaves keep frames, so the
/// others skip all work for them. It descends into the nearest child directly
/// and pushes the others far to near. A stack entry is 16 bytes; frames go to
/// a parallel array. Cull false drops the leaves' hull cull (an ablation:
/// the paper's leaf test); the hits are the same. `hit` comes in as the best
/// so far (usually none). Hits name the model's curve (Bvh::model_curve),
/// which also breaks ties as brute force does. Simd selects the SIMD node
/// tests and the AVX piece test, which give the scalar reference's hits bit
/// for bit (tests/variants checks it).
template <int W, bool Count, bool Simd, QuantFrames Quant, LeafLayout Leaf, bool Cull = true>
void traverse_as(const TraversalContext<W, Count, Simd, Leaf, Cull>& ctx, const RayPrecomp& r, Hit& hit,
                 TraversalCounters& counters) {
  using namespace detail;
  const BvhOf<W>& bvh = ctx.bvh;
  if (bvh.root.is_empty() || !r.valid()) return;
  constexpr bool Boxes = Leaf != LeafLayout::refs;
  const NodePrefetch<W, Leaf>& prefetch_node = ctx.prefetch_node;
  const LeafTest<Count, Simd, Leaf, W, Cull>& visit_leaf = ctx.visit_leaf;
  const bool quant_obb = ctx.quant_obb;
  auto needs_frame = [](NodeRef c) {
    return (Quant == QuantFrames::parent && c.type() == NodeType::quant) || (Boxes && c.type() == NodeType::leaf);
  };
  RawArray<StackEntry, traversal_stack_size(W)> stack;
  RawArray<ChildFrame, traversal_stack_size(W)> frames;
  int sp = 0;
  NodeRef ref = bvh.root;
  // The frame of `ref`, if it needs one: the root's box, or the ray in it.
  ChildFrame frame = Boxes && ref.type() == NodeType::leaf ? as_frame(leaf_ray<Leaf>(r, bvh.root_box)) : as_frame(bvh.root_box);
  Found<W> f;
  // Found child c pushed (its lines asked for at once), or visited next.
  auto push = [&](int c) __attribute__((always_inline)) {
    prefetch_node(f.ref[c]);
    if (needs_frame(f.ref[c])) frames.put(sp, f.frame[c]);
    stack.put(sp++, {f.ref[c], f.entry[c]});
  };
  auto go_to = [&](int c) __attribute__((always_inline)) {
    ref = f.ref[c];
    if (needs_frame(ref)) frame = f.frame[c];
  };
  for (;;) {
    const float tfar = std::min(r.ray.tfar, hit.t);
    f.n = 0;
    // On the type's low two bits: obb4 (5) goes with obb (1), quant_framed
    // (6) with quant (2), and a reference here is never empty (4), so four
    // cases.
    static_assert((unsigned(NodeType::obb4) & 3u) == unsigned(NodeType::obb) && unsigned(NodeType::empty) == 4);
    static_assert((unsigned(NodeType::quant_framed) & 3u) == unsigned(NodeType::quant));
    assert(!ref.is_empty() && (W == 8 || ref.type() != NodeType::obb4));
    switch (NodeType(ref.bits & 3u)) {
      case NodeType::aabb:
        if constexpr (Count) ++counters.visits_aabb;
        visit_aabb<Simd, Quant, Leaf>(bvh.aabb_nodes[ref.index()], r, tfar, f);
        break;
      case NodeType::quant:
        if constexpr (Count) ++counters.visits_quant;
        visit_quant<Simd, Quant, Leaf>(bvh, ref, frame, r, tfar, f);
        break;
      case NodeType::obb:
        if constexpr (Count) ++counters.visits_obb;
        if (W == 8 && ref.type() == NodeType::obb4) visit_obb<Simd, Leaf>(bvh.obb4_nodes[ref.index()], r, tfar, f);
        else if (quant_obb) visit_quant_obb<Simd, Leaf>(bvh.quant_obb_nodes[ref.index()], r, tfar, f);
        else visit_obb<Simd, Leaf>(bvh.obb_nodes[ref.index()], r, tfar, f);
        break;
      case NodeType::leaf:
        visit_leaf(ref, frame, r, tfar, hit, counters);
        break;
      default:
        break;
    }
    if (order_children(f, push, go_to)) continue;
    // Pop the next node the ray can still reach before its closest hit.
    for (;;) {
      if (sp == 0) return;
      const StackEntry& e = stack[--sp];
      if (e.entry <= std::min(r.ray.tfar, hit.t)) break;
    }
    ref = stack[sp].ref;
    if (needs_frame(ref)) frame = frames[sp];
  }
}

/// The same, its context made for this one ray.
template <int W, bool Count, bool Simd, QuantFrames Quant, LeafLayout Leaf, bool Cull = true>
void traverse_as(const BvhOf<W>& bvh, const RayPrecomp& r, Hit& hit, TraversalCounters& counters) {
  traverse_as<W, Count, Simd, Quant, Leaf, Cull>(TraversalContext<W, Count, Simd, Leaf, Cull>(bvh), r, hit, counters);
}

/// Calls f.template operator()<Quant, Leaf>() for the layout's constants, so
/// that code picked once per hierarchy (a variant's trace function, made when
/// it is built) runs with them fixed.
template <class F>
decltype(auto) with_layout(TraversalLayout l, F&& f) {
  auto by_leaf = [&]<QuantFrames Q>() -> decltype(auto) {
    switch (l.leaf) {
      case LeafLayout::boxes: return f.template operator()<Q, LeafLayout::boxes>();
      case LeafLayout::obbs: return f.template operator()<Q, LeafLayout::obbs>();
      case LeafLayout::axis_obbs: return f.template operator()<Q, LeafLayout::axis_obbs>();
      default: return f.template operator()<Q, LeafLayout::refs>();
    }
  };
  switch (l.quant) {
    case QuantFrames::parent: return by_leaf.template operator()<QuantFrames::parent>();
    case QuantFrames::own: return by_leaf.template operator()<QuantFrames::own>();
    default: return by_leaf.template operator()<QuantFrames::none>();
  }
}

}  // namespace hb

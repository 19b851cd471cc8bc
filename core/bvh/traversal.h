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
#include <span>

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

/// Closest hit of one ray through a hierarchy of that layout (Quant, Leaf),
/// as a walk of node visits that can pause after any visit: traverse_as
/// takes a ray's visits one after another, traverse_in_turn those of several
/// rays in turn. Only the paper's quantized nodes and boxed leaves keep
/// frames, so the others skip all work for them. It descends into the nearest
/// child directly and pushes the others far to near. A stack entry is 16
/// bytes; frames go to a parallel array. Cull false drops the leaves' hull
/// cull (an ablation: the paper's leaf test); the hits are the same. The hit
/// starts as the best so far (usually none). Hits name the model's curve
/// (Bvh::model_curve), which also breaks ties as brute force does, so the
/// order in which rays take their visits changes no hit. Simd selects the
/// SIMD node tests and the AVX piece test, which give the scalar reference's
/// hits bit for bit (tests/variants checks it).
template <int W, bool Count, bool Simd, QuantFrames Quant, LeafLayout Leaf, bool Cull = true>
class RayWalk {
 public:
  using Context = TraversalContext<W, Count, Simd, Leaf, Cull>;
  /// What a walk indexes: the found children and the stacks. They live
  /// apart from its other state, which the compiler can then keep in
  /// registers (stores into the arrays could otherwise alias it).
  struct Arrays {
    detail::Found<W> f;
    detail::RawArray<detail::StackEntry, traversal_stack_size(W)> stack;
    detail::RawArray<detail::ChildFrame, traversal_stack_size(W)> frames;
  };
  /// Ray r toward `hit`, its found children and stacks in `a` (a, r, hit and
  /// ctx.bvh must outlive the walk); false when it has nothing to visit.
  [[gnu::always_inline]] bool start(const Context& ctx, Arrays& a, const RayPrecomp& r, Hit& hit) {
    const BvhOf<W>& bvh = ctx.bvh;
    if (bvh.root.is_empty() || !r.valid()) return false;
    a_ = &a;
    bvh_ = &bvh;
    quant_obb_ = ctx.quant_obb;
    r_ = &r;
    hit_ = &hit;
    sp_ = 0;
    ref_ = bvh.root;
    // The frame of the root, if it needs one: its box, or the ray in it.
    frame_ = kBoxes && ref_.type() == NodeType::leaf ? detail::as_frame(leaf_ray<Leaf>(r, bvh.root_box))
                                                     : detail::as_frame(bvh.root_box);
    return true;
  }

  /// One node visit; false when no node is left that the ray can reach before
  /// its closest hit. Ahead: the next node's lines are asked for at once, for
  /// a walk that pauses now (traverse_in_turn).
  template <bool Ahead>
  [[gnu::always_inline]] bool step(const Context& ctx, TraversalCounters& counters) {
    using namespace detail;
    const BvhOf<W>& bvh = *bvh_;
    const RayPrecomp& r = *r_;
    detail::Found<W>& found = a_->f;
    auto& stack = a_->stack;
    auto& frames = a_->frames;
    // Found child c pushed (its lines asked for at once), or visited next.
    auto push = [&](int c) __attribute__((always_inline)) {
      ctx.prefetch_node(found.ref[c]);
      if (needs_frame(found.ref[c])) frames.put(sp_, found.frame[c]);
      stack.put(sp_++, {found.ref[c], found.entry[c]});
    };
    auto go_to = [&](int c) __attribute__((always_inline)) {
      ref_ = found.ref[c];
      if (needs_frame(ref_)) frame_ = found.frame[c];
    };
    found.n = 0;
    const float tfar = std::min(r.ray.tfar, hit_->t);
    // On the type's low two bits: obb4 (5) goes with obb (1), quant_framed
    // (6) with quant (2), and a reference here is never empty (4), so four
    // cases.
    static_assert((unsigned(NodeType::obb4) & 3u) == unsigned(NodeType::obb) && unsigned(NodeType::empty) == 4);
    static_assert((unsigned(NodeType::quant_framed) & 3u) == unsigned(NodeType::quant));
    assert(!ref_.is_empty() && (W == 8 || ref_.type() != NodeType::obb4));
    switch (NodeType(ref_.bits & 3u)) {
      case NodeType::aabb:
        if constexpr (Count) ++counters.visits_aabb;
        visit_aabb<Simd, Quant, Leaf>(bvh.aabb_nodes[ref_.index()], r, tfar, found);
        break;
      case NodeType::quant:
        if constexpr (Count) ++counters.visits_quant;
        visit_quant<Simd, Quant, Leaf>(bvh, ref_, frame_, r, tfar, found);
        break;
      case NodeType::obb:
        if constexpr (Count) ++counters.visits_obb;
        if (W == 8 && ref_.type() == NodeType::obb4) visit_obb<Simd, Leaf>(bvh.obb4_nodes[ref_.index()], r, tfar, found);
        else if (quant_obb_) visit_quant_obb<Simd, Leaf>(bvh.quant_obb_nodes[ref_.index()], r, tfar, found);
        else visit_obb<Simd, Leaf>(bvh.obb_nodes[ref_.index()], r, tfar, found);
        break;
      case NodeType::leaf:
        ctx.visit_leaf(ref_, frame_, r, tfar, *hit_, counters);
        break;
      default:
        break;
    }
    if (!order_children(found, push, go_to)) {
      // Pop the next node the ray can still reach before its closest hit.
      for (;;) {
        if (sp_ == 0) return false;
        const StackEntry& e = stack[--sp_];
        if (e.entry <= std::min(r.ray.tfar, hit_->t)) break;
      }
      ref_ = stack[sp_].ref;
      if (needs_frame(ref_)) frame_ = frames[sp_];
    }
    if constexpr (Ahead) ctx.prefetch_node(ref_);
    return true;
  }

 private:
  static constexpr bool kBoxes = Leaf != LeafLayout::refs;
  [[gnu::always_inline]] static bool needs_frame(NodeRef c) {
    return (Quant == QuantFrames::parent && c.type() == NodeType::quant) || (kBoxes && c.type() == NodeType::leaf);
  }

  // Copies of what every visit reads, so that one ray's walk keeps them in
  // registers (stores to the stacks could alias them in the context).
  const BvhOf<W>* bvh_ = nullptr;
  bool quant_obb_ = false;
  const RayPrecomp* r_ = nullptr;
  Hit* hit_ = nullptr;
  NodeRef ref_;                ///< the node visited next
  detail::ChildFrame frame_;   ///< its frame, if it needs one
  int sp_ = 0;
  Arrays* a_ = nullptr;
};

/// One ray's closest hit, its visits one after another.
template <int W, bool Count, bool Simd, QuantFrames Quant, LeafLayout Leaf, bool Cull = true>
void traverse_as(const TraversalContext<W, Count, Simd, Leaf, Cull>& ctx, const RayPrecomp& r, Hit& hit,
                 TraversalCounters& counters) {
  using Walk = RayWalk<W, Count, Simd, Quant, Leaf, Cull>;
  typename Walk::Arrays arrays;
  Walk walk;
  if (!walk.start(ctx, arrays, r, hit)) return;
  while (walk.template step<false>(ctx, counters)) {
  }
}

/// The most rays traverse_in_turn takes in turn.
inline constexpr int kMaxRaysInTurn = 8;

/// hits[i] = the closest hit of rays[i] (from none), up to `in_turn` rays
/// (1 … kMaxRaysInTurn) at a time: each takes one node visit and asks for
/// the lines of its next node, and the others take theirs while those lines
/// come, so that one ray's wait on memory overlaps the others' work. A ray
/// that is done makes room for the next. Each ray makes the same visits, so
/// has the same hit and counters, as through traverse_as.
template <int W, bool Count, bool Simd, QuantFrames Quant, LeafLayout Leaf, bool Cull = true>
void traverse_in_turn(const TraversalContext<W, Count, Simd, Leaf, Cull>& ctx, std::span<const Ray> rays,
                      std::span<Hit> hits, int in_turn, TraversalCounters& counters) {
  assert(in_turn >= 1 && in_turn <= kMaxRaysInTurn && rays.size() == hits.size());
  using Walk = RayWalk<W, Count, Simd, Quant, Leaf, Cull>;
  typename Walk::Arrays arrays[kMaxRaysInTurn];
  Walk walk[kMaxRaysInTurn];
  detail::RawArray<RayPrecomp, kMaxRaysInTurn> ray;
  size_t next = 0;
  // Slot s starts the next ray that has anything to visit; false when none is left.
  auto start = [&](int s) __attribute__((always_inline)) {
    while (next < rays.size()) {
      const size_t i = next++;
      hits[i] = Hit{};
      ray.put(s, RayPrecomp(rays[i]));
      if (walk[s].start(ctx, arrays[s], ray[s], hits[i])) return true;
    }
    return false;
  };
  int live[kMaxRaysInTurn];  // the slots with a ray under way
  int n = 0;
  for (int s = 0; s < in_turn; ++s)
    if (start(s)) live[n++] = s;
  while (n > 0) {
    for (int j = 0; j < n;) {
      const int s = live[j];
      if (walk[s].template step<true>(ctx, counters) || start(s)) ++j;
      else live[j] = live[--n];
    }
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

// Single-ray closest-hit traversal of every layout (Section 3.4): nearest
// child first, dispatch on the child reference's type, the stack carrying the
// decoded box a quantized node needs as its frame (and, for boxed leaves, the
// ray in the leaf's frame); leaves cull segments whose control-point hull
// misses the ray (segment_cull.h; boxed leaves first by their boxes, and
// oriented ones by those alone) and run the reference line-piece test with
// 2^(L−s) pieces per segment on the rest. Counting is a template flag of the
// same code, so the timed traversal pays nothing for it.
#pragma once

#include <bit>
#include <cassert>
#include <cstdint>
#include <memory>
#include <new>

#include "core/bvh/bvh.h"
#include "core/bvh/leaf_boxes.h"
#include "core/bvh/node_tests.h"
#include "core/intersect/line_pieces_simd.h"
#include "core/intersect/segment_cull.h"

namespace hb {

/// Exact per-ray-set counters (sums over rays).
struct TraversalCounters {
  uint64_t visits_aabb = 0;    ///< AABB nodes visited (all their boxes tested)
  uint64_t visits_quant = 0;   ///< quantized nodes visited
  uint64_t visits_obb = 0;     ///< OBB nodes visited
  uint64_t visits_leaf = 0;    ///< leaves visited
  uint64_t segment_tests = 0;  ///< segment references reached in leaves
  uint64_t segment_loads = 0;  ///< of those, the ones whose curve is loaded and culled (boxed leaves: box entered)
  uint64_t piece_tests = 0;    ///< line pieces tested
  TraversalCounters& operator+=(const TraversalCounters& o) {
    visits_aabb += o.visits_aabb; visits_quant += o.visits_quant; visits_obb += o.visits_obb;
    visits_leaf += o.visits_leaf; segment_tests += o.segment_tests; segment_loads += o.segment_loads;
    piece_tests += o.piece_tests;
    return *this;
  }
  /// Calls f(name, value) for each counter: the names of `trace --stats` and results.csv.
  template <class F>
  void for_each(F&& f) const {
    f("visits_aabb", visits_aabb); f("visits_quant", visits_quant); f("visits_obb", visits_obb);
    f("visits_leaf", visits_leaf); f("segment_tests", segment_tests); f("segment_loads", segment_loads);
    f("piece_tests", piece_tests);
  }
};

namespace detail {

/// A node still to visit: its reference and the distance at which the ray
/// enters its box.
struct StackEntry {
  NodeRef ref;
  float entry;
};

/// Uninitialised storage for n values: a per-ray stack of constructed entries
/// would write all of them on every ray (docs/performance.md).
template <class T, int N>
struct RawArray {
  alignas(T) unsigned char bytes[sizeof(T) * N];
  void put(int i, const T& e) { std::construct_at(reinterpret_cast<T*>(bytes) + i, e); }
  const T& operator[](int i) const { return *std::launder(reinterpret_cast<const T*>(bytes) + i); }
};

/// What a child needs from its parent to be visited: a quantized node its
/// box (the frame its children decode in), a boxed leaf the ray in its frame
/// (LeafRay). 24 bytes either way, so one array carries both; a frame is
/// copied only for the children that need one.
struct ChildFrame {
  float v[6];
};
static_assert(sizeof(Box3f) == sizeof(ChildFrame) && sizeof(LeafRay) == sizeof(ChildFrame));
inline ChildFrame as_frame(const Box3f& b) { return std::bit_cast<ChildFrame>(b); }
inline ChildFrame as_frame(const LeafRay& l) { return std::bit_cast<ChildFrame>(l); }
inline Box3f as_box(const ChildFrame& f) { return std::bit_cast<Box3f>(f); }
inline LeafRay as_leaf_ray(const ChildFrame& f) { return std::bit_cast<LeafRay>(f); }

/// The children of one node that the ray enters: reference, entry distance
/// and frame (for quantized nodes and boxed leaves; any value for others).
template <int W>
struct Found {
  int n = 0;
  NodeRef ref[W];
  float entry[W];
  ChildFrame frame[W];
};

/// The children of an OBB node of N slots that the ray enters, into `f`
/// (with boxed leaves, each with the ray in its box: read only for leaves).
template <bool Simd, LeafLayout Leaf, int N, int W>
[[gnu::always_inline]] inline void visit_obb(const OBBNode<N>& n, const RayPrecomp& r, float tfar, Found<W>& f) {
  constexpr bool Boxes = Leaf != LeafLayout::refs;
  UnitRays<N> unit;
  UnitRays<N>* want = Boxes ? &unit : nullptr;
  ChildHits<N> h = Simd ? intersect_children_simd(n, r, tfar, want) : intersect_children_scalar(n, r, tfar, want);
  if constexpr (Boxes) to_leaf_rays<Simd, Leaf>(unit);
  for (int m = h.mask; m; m &= m - 1) {
    int i = __builtin_ctz(m);
    f.ref[f.n] = n.child[i];
    f.entry[f.n] = h.entry[i];
    if constexpr (Boxes) f.frame[f.n] = as_frame(leaf_ray<Leaf>(unit, i));
    ++f.n;
  }
}

/// Sort key of found child i: its entry distance's bits made to order as
/// unsigned integers (−0 taken as +0, which `<` does not tell apart), then i,
/// so keys order as a stable sort by entry orders the children.
inline uint64_t entry_key(float entry, int i) {
  const uint32_t b = std::bit_cast<uint32_t>(entry + 0.0f);
  const uint32_t ordered = b ^ (uint32_t(int32_t(b) >> 31) | 0x80000000u);
  return uint64_t(ordered) << 32 | uint32_t(i);
}
/// Keys in ascending order by a sorting network (for 4 and 8 keys; a fixed
/// sequence of compare-exchanges, without branches to mispredict).
template <int N>
[[gnu::always_inline]] inline void sort_keys(uint64_t (&k)[N]) {
  static_assert(N == 4 || N == 8);
  auto cx = [&](int i, int j) __attribute__((always_inline)) {
    const uint64_t a = k[i], b = k[j];
    k[i] = std::min(a, b), k[j] = std::max(a, b);
  };
  if constexpr (N == 4) {
    cx(0, 1), cx(2, 3), cx(0, 2), cx(1, 3), cx(1, 2);
  } else {
    cx(0, 2), cx(1, 3), cx(4, 6), cx(5, 7), cx(0, 4), cx(1, 5), cx(2, 6), cx(3, 7), cx(0, 1), cx(2, 3);
    cx(4, 5), cx(6, 7), cx(2, 4), cx(3, 5), cx(1, 4), cx(3, 6), cx(1, 2), cx(3, 4), cx(5, 6);
  }
}

}  // namespace detail

/// Entries a traversal stack of W-wide nodes may need: W − 1 per level on a
/// path of at most 64 nodes (kMaxSahDepth, binned_sah_builder.h, bounds it), plus one.
inline constexpr int traversal_stack_size(int W) { return W == 4 ? 256 : 512; }
static_assert(traversal_stack_size(4) >= 3 * 64 + 1 && traversal_stack_size(8) >= 7 * 64 + 1);

namespace detail {

/// Where a hierarchy's quantized nodes find their frame: it has none, or the
/// paper's (the parent's box, carried on the stack), or framed ones (in the node).
enum class QuantFrames { none, parent, own };

/// The loop of traverse(), for hierarchies by their quantized nodes (Quant)
/// and with boxed leaves (Leaf) or the paper's: only the paper's quantized
/// nodes and boxed leaves keep frames, so the others skip all work for them. It descends into the nearest child
/// directly and pushes the others far to near. A stack entry is 16 bytes;
/// frames go to a parallel array.
template <int W, bool Count, bool Simd, QuantFrames Quant, LeafLayout Leaf>
void traverse_layout(const BvhOf<W>& bvh, const RayPrecomp& r, Hit& hit, TraversalCounters& counters) {
  if (bvh.root.is_empty() || !r.valid()) return;
  constexpr bool Boxes = Leaf != LeafLayout::refs;
  constexpr unsigned kCodeBytes = leaf_code_bytes(Leaf);
  // Pushed children are asked for at once, so their loads overlap the work
  // before they are popped: where a reference's node begins, by type (for a
  // leaf, its codes or references), without a branch.
  // Indexed by the reference's type (0 … 7; obb4 only in 8-wide hierarchies,
  // empty and the unused type never pushed).
  const char* const base[8] = {reinterpret_cast<const char*>(bvh.aabb_nodes.data()),
                               reinterpret_cast<const char*>(bvh.obb_nodes.data()),
                               reinterpret_cast<const char*>(bvh.quant_nodes.data()),
                               Boxes ? reinterpret_cast<const char*>(bvh.leaf_boxes.data())
                                     : reinterpret_cast<const char*>(bvh.leaf_refs.data()),
                               nullptr,
                               reinterpret_cast<const char*>(bvh.obb4_nodes.data()),
                               reinterpret_cast<const char*>(bvh.framed_quant_nodes.data()),
                               nullptr};
  static constexpr unsigned kShift[8] = {3, 3, 3, 7, 3, 3, 3, 3};
  static constexpr unsigned kStride[8] = {sizeof(AABBNode<W>), sizeof(OBBNode<W>), sizeof(QuantNode<W>),
                                          Boxes ? kCodeBytes : unsigned(sizeof(SegmentRef)), 0,
                                          sizeof(OBBNode<4>), sizeof(FramedQuantNode<W>), 0};
  // One line more the same way, for every type alike (so without a branch):
  // 192 bytes on, the last line of a 4-wide OBB node (past the end of the
  // smaller nodes, and at width 8 the line asked for below), and a boxed
  // leaf's first line of (32-bit) references. As addresses, not pointers: a
  // type without nodes has no array to offset.
  using LeafRef = std::conditional_t<Boxes, SegmentRef32, SegmentRef>;
  const LeafRef* const leaf_refs = [&] {
    if constexpr (Boxes) return bvh.leaf_refs32.data();
    else return bvh.leaf_refs.data();
  }();
  const uintptr_t base_more[8] = {
      uintptr_t(base[0]) + 192, uintptr_t(base[1]) + 192, uintptr_t(base[2]) + 192,
      uintptr_t(leaf_refs) + (Boxes ? 0 : 192), 0, uintptr_t(base[5]) + 192, uintptr_t(base[6]) + 192, 0};
  static constexpr unsigned kStrideMore[8] = {kStride[0], kStride[1], kStride[2], unsigned(sizeof(LeafRef)),
                                              0, kStride[5], kStride[6], 0};
  auto prefetch_node = [&](NodeRef c) __attribute__((always_inline)) {
    const unsigned t = unsigned(c.bits & 7u);  // empty children are never pushed
    const char* p = base[t] + (c.bits >> kShift[t]) * kStride[t];
    __builtin_prefetch(p);
    __builtin_prefetch(p + 64);
    __builtin_prefetch(p + 128);
    __builtin_prefetch(reinterpret_cast<const void*>(base_more[t] + (c.bits >> kShift[t]) * kStrideMore[t]));
    // An 8-wide AABB node spans 4 lines (a boxed leaf of 16 its codes 5); the
    // rest of an 8-wide OBB node's 7 come on demand (asking for them too
    // measured no gain).
    if constexpr (W == 8) __builtin_prefetch(p + 192);
  };
  auto needs_frame = [](NodeRef c) {
    return (Quant == QuantFrames::parent && c.type() == NodeType::quant) || (Boxes && c.type() == NodeType::leaf);
  };
  const Curve* curves = bvh.curves->data();
  const unsigned largest_leaf = bvh.largest_leaf;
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
    // cases, as before obb4.
    static_assert((unsigned(NodeType::obb4) & 3u) == unsigned(NodeType::obb) && unsigned(NodeType::empty) == 4);
    static_assert((unsigned(NodeType::quant_framed) & 3u) == unsigned(NodeType::quant));
    assert(!ref.is_empty() && (W == 8 || ref.type() != NodeType::obb4));
    switch (NodeType(ref.bits & 3u)) {
      case NodeType::aabb: {
        if constexpr (Count) ++counters.visits_aabb;
        const AABBNode<W>& n = bvh.aabb_nodes[ref.index()];
        ChildHits<W> h = Simd ? intersect_children_simd(n, r, tfar) : intersect_children_scalar(n, r, tfar);
        for (int m = h.mask; m; m &= m - 1) {
          int i = __builtin_ctz(m);
          f.ref[f.n] = n.child[i];
          f.entry[f.n] = h.entry[i];
          if (Quant == QuantFrames::parent && n.child[i].type() == NodeType::quant) f.frame[f.n] = as_frame(n.box(i));
          if (Boxes && n.child[i].type() == NodeType::leaf) f.frame[f.n] = as_frame(leaf_ray<Leaf>(r, n.box(i)));
          ++f.n;
        }
        break;
      }
      case NodeType::quant: {
        if constexpr (Count) ++counters.visits_quant;
        // The paper's node decodes in its frame (the box its parent kept), a
        // framed one in its own; then the same codes and children either way.
        DecodedBoxes<W> boxes;
        ChildHits<W> h;
        const QuantNode<W>* q;
        if constexpr (Quant == QuantFrames::own) {
          const FramedQuantNode<W>& n = bvh.framed_quant_nodes[ref.index()];
          q = &n.q;
          h = Simd ? intersect_children_simd(n, r, tfar, boxes) : intersect_children_scalar(n, r, tfar, boxes);
        } else {
          q = &bvh.quant_nodes[ref.index()];
          const Box3f own = as_box(frame);
          h = Simd ? intersect_children_simd(*q, own, r, tfar, boxes)
                   : intersect_children_scalar(*q, own, r, tfar, boxes);
        }
        for (int m = h.mask; m; m &= m - 1) {
          int i = __builtin_ctz(m);
          f.ref[f.n] = q->child[i];
          f.entry[f.n] = h.entry[i];
          // A boxed leaf gets the ray in its box; a child of the paper's node
          // its decoded box, the frame it decodes in if it is quantized
          // (framed nodes need none).
          if (Boxes && q->child[i].type() == NodeType::leaf) f.frame[f.n] = as_frame(leaf_ray<Leaf>(r, boxes, i));
          else if constexpr (Quant != QuantFrames::own) f.frame[f.n] = as_frame(boxes.box(i));
          ++f.n;
        }
        break;
      }
      case NodeType::obb:
        if constexpr (Count) ++counters.visits_obb;
        if (W == 8 && ref.type() == NodeType::obb4) visit_obb<Simd, Leaf>(bvh.obb4_nodes[ref.index()], r, tfar, f);
        else visit_obb<Simd, Leaf>(bvh.obb_nodes[ref.index()], r, tfar, f);
        break;
      case NodeType::leaf: {
        if constexpr (Count) {
          ++counters.visits_leaf;
          counters.segment_tests += ref.leaf_count();
        }
        const LeafRef* refs = leaf_refs + ref.leaf_first();
        const unsigned count = ref.leaf_count();
        auto test = [&](unsigned k) __attribute__((always_inline)) {
          const SegmentRef own = refs[k].ref();
          const RayCurve rc = to_ray_space(r, curves[own.curve()]);
          // The hull cull, except behind oriented leaf boxes, which leave it
          // too little to cull to pay for itself.
          if (Leaf != LeafLayout::obbs && !segment_may_hit(r, rc, own, std::min(r.ray.tfar, hit.t))) return;
          const SegmentRef seg = own.with_curve(bvh.model_curve(uint32_t(own.curve())));
          unsigned pieces = Simd ? intersect_segment_simd(r, rc, seg, bvh.levels, hit)
                                 : intersect_segment(r, rc, seg, bvh.levels, hit);
          if constexpr (Count) counters.piece_tests += pieces;
        };
        // All the leaf's curves asked for at once, so that their loads overlap
        // the test of its boxes (boxed leaves) or of the curves before them.
        // A fixed number, 4, 8 or 16, as the hierarchy's largest leaf needs,
        // and so past the leaf's own references into the next leaf's (or the
        // padding after the last, kLeafRefPadding): a loop of the leaf's own
        // count mispredicts its exit, one of a count known only at run time
        // is not unrolled, and clamping the index to the leaf costs a little.
        auto prefetch_curves = [&]<unsigned N>() __attribute__((always_inline)) {
          for (unsigned k = 0; k < N; ++k) __builtin_prefetch(curves + refs[k].curve());
        };
        if (largest_leaf > 8) prefetch_curves.template operator()<16>();
        else if (largest_leaf > 4) prefetch_curves.template operator()<8>();
        else prefetch_curves.template operator()<4>();
        if constexpr (Boxes) {
          // Only the segments whose box the ray enters.
          const uint8_t* codes = bvh.leaf_boxes.data() + kCodeBytes * ref.leaf_first();
          const unsigned todo = leaf_mask<Leaf, Simd>(codes, count, as_leaf_ray(frame), r.ray.tnear, tfar);
          if constexpr (Count) counters.segment_loads += unsigned(__builtin_popcount(todo));
          for (unsigned m = todo; m; m &= m - 1) test(unsigned(__builtin_ctz(m)));
        } else {
          if constexpr (Count) counters.segment_loads += count;
          for (unsigned k = 0; k < count; ++k) test(k);
        }
        break;
      }
      default:
        break;
    }
    // Nearest child next; the others pushed far to near (ties in child
    // order). One or two children, the most common cases, without the sort.
    if (f.n == 1) {
      go_to(0);
      continue;
    }
    if (f.n == 2) {
      const int near = f.entry[1] < f.entry[0] ? 1 : 0;
      push(1 - near);
      go_to(near);
      continue;
    }
    if (f.n > 0) {
      // Three or more: by a sorting network of 4 keys, or of 8 at width 8
      // (keys past f.n the largest), which has no comparisons to mispredict.
      auto order = [&]<int N>() __attribute__((always_inline)) {
        uint64_t key[N];
        for (int i = 0; i < N; ++i) key[i] = i < f.n ? entry_key(f.entry[i], i) : ~uint64_t(0);
        sort_keys(key);
        for (int i = f.n - 1; i > 0; --i) push(int(uint32_t(key[i])));
        go_to(int(uint32_t(key[0])));
      };
      if (W == 8 && f.n > 4) order.template operator()<8>();
      else order.template operator()<4>();
      continue;
    }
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

}  // namespace detail

/// Closest hit of one ray. `hit` comes in as the best so far (usually none).
/// Hits name the model's curve (Bvh::model_curve), which also breaks ties as
/// brute force does.
/// Simd selects the SIMD node tests and the AVX piece test, which give the
/// scalar reference's hits bit for bit (tests/variants checks it).
template <bool Count, bool Simd = true, int W>
void traverse(const BvhOf<W>& bvh, const RayPrecomp& r, Hit& hit, TraversalCounters& counters) {
  auto run = [&]<LeafLayout Leaf>() {
    using detail::QuantFrames;
    if (!bvh.quant_nodes.empty())
      detail::traverse_layout<W, Count, Simd, QuantFrames::parent, Leaf>(bvh, r, hit, counters);
    else if (!bvh.framed_quant_nodes.empty())
      detail::traverse_layout<W, Count, Simd, QuantFrames::own, Leaf>(bvh, r, hit, counters);
    else
      detail::traverse_layout<W, Count, Simd, QuantFrames::none, Leaf>(bvh, r, hit, counters);
  };
  switch (bvh.leaf_layout) {
    case LeafLayout::refs: run.template operator()<LeafLayout::refs>(); break;
    case LeafLayout::boxes: run.template operator()<LeafLayout::boxes>(); break;
    case LeafLayout::obbs: run.template operator()<LeafLayout::obbs>(); break;
  }
}

}  // namespace hb

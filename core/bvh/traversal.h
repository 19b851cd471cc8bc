// Single-ray closest-hit traversal of every layout (Section 3.4): nearest
// child first, dispatch on the child reference's type, the stack carrying the
// decoded box a quantized node needs as its frame; leaves run the reference
// line-piece test with 2^(L−s) pieces per segment. Counting is a template
// flag of the same code, so the timed traversal pays nothing for it.
#pragma once

#include <cstdint>
#include <memory>
#include <new>

#include "core/bvh/bvh.h"
#include "core/bvh/node_tests.h"
#include "core/intersect/line_pieces_simd.h"

namespace hb {

/// Exact per-ray-set counters (sums over rays).
struct TraversalCounters {
  uint64_t visits_aabb = 0;    ///< AABBNode4 visited (its four boxes tested)
  uint64_t visits_quant = 0;   ///< QuantNode4 visited
  uint64_t visits_obb = 0;     ///< OBBNode4 visited
  uint64_t visits_leaf = 0;    ///< leaves visited
  uint64_t segment_tests = 0;  ///< segment references tested in leaves
  uint64_t piece_tests = 0;    ///< line pieces tested
  TraversalCounters& operator+=(const TraversalCounters& o) {
    visits_aabb += o.visits_aabb; visits_quant += o.visits_quant; visits_obb += o.visits_obb;
    visits_leaf += o.visits_leaf; segment_tests += o.segment_tests; piece_tests += o.piece_tests;
    return *this;
  }
  /// Calls f(name, value) for each counter: the names of `trace --stats` and results.csv.
  template <class F>
  void for_each(F&& f) const {
    f("visits_aabb", visits_aabb); f("visits_quant", visits_quant); f("visits_obb", visits_obb);
    f("visits_leaf", visits_leaf); f("segment_tests", segment_tests); f("piece_tests", piece_tests);
  }
};

namespace detail {

struct StackEntry {
  NodeRef ref;
  float entry;  ///< distance at which the ray enters the child's box
  Box3f box;    ///< the child's axis-aligned box (a quantized node's frame)
};

/// Uninitialised storage for n stack entries: a per-ray stack of constructed
/// entries would write all of them (their members have initialisers) on every
/// ray, which cost 40% of traversal time in perf.
template <int N>
struct RawStack {
  alignas(StackEntry) unsigned char bytes[sizeof(StackEntry) * N];
  void put(int i, const StackEntry& e) { std::construct_at(reinterpret_cast<StackEntry*>(bytes) + i, e); }
  const StackEntry& operator[](int i) const { return *std::launder(reinterpret_cast<const StackEntry*>(bytes) + i); }
};

}  // namespace detail

inline constexpr int kTraversalStackSize = 256;

/// Closest hit of one ray. `hit` comes in as the best so far (usually none).
/// Simd selects the SSE node tests and the AVX piece test, which give the
/// scalar reference's hits bit for bit (tests/variants checks it).
template <bool Count, bool Simd = true>
void traverse(const Bvh& bvh, const RayPrecomp& r, Hit& hit, TraversalCounters& counters) {
  using detail::StackEntry;
  if (bvh.root.is_empty() || !r.valid()) return;
  const Curve* curves = bvh.curves->data();
  detail::RawStack<kTraversalStackSize> stack;
  int sp = 0;
  stack.put(sp++, {bvh.root, r.ray.tnear, bvh.root_box});

  // Children that passed the box test, sorted near to far before pushing.
  detail::RawStack<4> found_storage;
  StackEntry* found = reinterpret_cast<StackEntry*>(found_storage.bytes);
  while (sp > 0) {
    const StackEntry cur = stack[--sp];
    const float tfar = std::min(r.ray.tfar, hit.t);
    if (cur.entry > tfar) continue;  // a closer hit was found meanwhile
    int nfound = 0;
    switch (cur.ref.type()) {
      case NodeType::aabb: {
        if constexpr (Count) ++counters.visits_aabb;
        const AABBNode4& n = bvh.aabb_nodes[cur.ref.index()];
        ChildHits h = Simd ? intersect_children_simd(n, r, tfar) : intersect_children_scalar(n, r, tfar);
        for (int m = h.mask; m; m &= m - 1) {
          int i = __builtin_ctz(m);
          std::construct_at(found + nfound++, StackEntry{n.child[i], h.entry[i], n.box(i)});
        }
        break;
      }
      case NodeType::quant: {
        if constexpr (Count) ++counters.visits_quant;
        const QuantNode4& n = bvh.quant_nodes[cur.ref.index()];
        Box3f boxes[4];
        ChildHits h = Simd ? intersect_children_simd(n, cur.box, r, tfar, boxes)
                           : intersect_children_scalar(n, cur.box, r, tfar, boxes);
        for (int m = h.mask; m; m &= m - 1) {
          int i = __builtin_ctz(m);
          std::construct_at(found + nfound++, StackEntry{n.child[i], h.entry[i], boxes[i]});
        }
        break;
      }
      case NodeType::obb: {
        if constexpr (Count) ++counters.visits_obb;
        const OBBNode4& n = bvh.obb_nodes[cur.ref.index()];
        ChildHits h = Simd ? intersect_children_simd(n, r, tfar) : intersect_children_scalar(n, r, tfar);
        for (int m = h.mask; m; m &= m - 1) {
          int i = __builtin_ctz(m);
          std::construct_at(found + nfound++, StackEntry{n.child[i], h.entry[i], Box3f{}});
        }
        break;
      }
      case NodeType::leaf: {
        if constexpr (Count) {
          ++counters.visits_leaf;
          counters.segment_tests += cur.ref.leaf_count();
        }
        const SegmentRef* refs = bvh.leaf_refs.data() + cur.ref.leaf_first();
        for (unsigned k = 0; k < cur.ref.leaf_count(); ++k) {
          const Curve& c = curves[refs[k].curve()];
          unsigned pieces = Simd ? intersect_segment_simd(r, c, refs[k], bvh.levels, hit)
                                 : intersect_segment(r, c, refs[k], bvh.levels, hit);
          if constexpr (Count) counters.piece_tests += pieces;
        }
        break;
      }
      case NodeType::empty:
        break;
    }
    // Insertion sort by entry distance, then push far to near.
    for (int i = 1; i < nfound; ++i)
      for (int j = i; j > 0 && found[j].entry < found[j - 1].entry; --j) std::swap(found[j], found[j - 1]);
    for (int i = nfound - 1; i >= 0; --i) stack.put(sp++, found[i]);
  }
}

}  // namespace hb

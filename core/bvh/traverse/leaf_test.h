// The leaf test of each leaf layout: the paper's leaves test every segment
// they reference; boxed leaves (core/bvh/leaf_boxes.h) first test all their
// segments' boxes at once and then only the segments whose box the ray
// enters. A segment is culled by its control-point hull (segment_cull.h) and
// otherwise tested by its 2^(L−s) line pieces (core/intersect/); without the
// cull (Cull false, the paper's leaf test) every segment's pieces are tested.
#pragma once

#include <algorithm>

#include "core/bvh/bvh.h"
#include "core/bvh/leaf_boxes.h"
#include "core/bvh/traverse/counters.h"
#include "core/bvh/traverse/prefetch.h"
#include "core/bvh/traverse/stack.h"
#include "core/intersect/line_pieces_simd.h"
#include "core/intersect/segment_cull.h"

namespace hb::detail {

/// The leaf test of a hierarchy, made once per ray: what it reads of the
/// hierarchy is loaded once, not at every leaf.
template <bool Count, bool Simd, LeafLayout Leaf, int W, bool Cull = true>
struct LeafTest {
  static constexpr bool Boxes = Leaf != LeafLayout::refs;
  const BvhOf<W>& bvh;
  const LeafRefOf<Leaf>* leaf_refs;
  const Curve* curves;
  unsigned largest_leaf;

  explicit LeafTest(const BvhOf<W>& b)
      : bvh(b), leaf_refs(NodePrefetch<W, Leaf>::leaf_refs(b)), curves(b.curves->data()),
        largest_leaf(b.largest_leaf) {}

  /// The leaf `ref`; `frame` is a boxed leaf's ray in its box (unused by the
  /// paper's leaves).
  [[gnu::always_inline]] void operator()(NodeRef ref, const ChildFrame& frame, const RayPrecomp& r, float tfar,
                                         Hit& hit, TraversalCounters& counters) const {
    if constexpr (Count) {
      ++counters.visits_leaf;
      counters.segment_tests += ref.leaf_count();
    }
    const LeafRefOf<Leaf>* refs = leaf_refs + ref.leaf_first();
    const unsigned count = ref.leaf_count();
    auto test = [&](unsigned k) __attribute__((always_inline)) {
      const SegmentRef own = refs[k].ref();
      const RayCurve rc = to_ray_space(r, curves[own.curve()]);
      // The hull cull, except behind oriented leaf boxes, which leave it
      // too little to cull to pay for itself.
      if (Cull && !oriented_leaf(Leaf) && !segment_may_hit(r, rc, own, std::min(r.ray.tfar, hit.t))) return;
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
      // Only the segments whose box the ray enters, and none whose box it
      // enters beyond the closest hit found so far (a hit in an earlier
      // segment of the leaf culls the rest, as it culls the stack's farther
      // entries). In the leaf's order: testing the nearest box first costs
      // more in mispredicted choices than it saves (docs/performance.md).
      constexpr unsigned kCodeBytes = leaf_code_bytes(Leaf);
      const uint8_t* codes = bvh.leaf_boxes.data() + kCodeBytes * ref.leaf_first();
      alignas(32) float entry[16];
      const unsigned todo = leaf_mask<Leaf, Simd>(codes, count, as_leaf_ray(frame), r.ray.tnear, tfar, entry);
      for (unsigned m = todo; m; m &= m - 1) {
        const unsigned k = unsigned(__builtin_ctz(m));
        if (entry[k] > hit.t) continue;
        if constexpr (Count) ++counters.segment_loads;
        test(k);
      }
    } else {
      if constexpr (Count) counters.segment_loads += count;
      for (unsigned k = 0; k < count; ++k) test(k);
    }
  }
};

}  // namespace hb::detail

// The leaf test of each leaf layout: the paper's leaves test every segment
// they reference; boxed leaves (core/bvh/leaf_boxes.h) first test all their
// segments' boxes at once and then only the segments whose box the ray
// enters. A segment is culled by its control-point hull (segment_cull.h) and
// otherwise tested by its 2^(L−s) line pieces (core/intersect/); without the
// cull (Cull false, the paper's leaf test) every segment's pieces are tested.
#pragma once

#include <algorithm>
#include <cstring>

#include "core/bvh/bvh.h"
#include "core/bvh/leaf_boxes.h"
#include "core/bvh/leaf_boxes16.h"
#include "core/bvh/traverse/counters.h"
#include "core/bvh/traverse/prefetch.h"
#include "core/bvh/traverse/stack.h"
#include "core/intersect/line_pieces_simd.h"
#include "core/intersect/segment_cull.h"

namespace hb::detail {

/// Whether a hierarchy's boxed leaves take the 16-lane tests (leaf_boxes16.h):
/// SIMD kernels built with AVX2, `allowed` (the CPU has the tests and the
/// variant's kernel asks for them), and a leaf that may take two eight-lane steps.
template <int W>
bool uses_leaf_tests16(const BvhOf<W>& b, bool simd, bool allowed) {
  return kSimdPieces && simd && allowed && b.leaf_layout != LeafLayout::refs && b.largest_leaf > 8;
}

/// The leaf test of a hierarchy, made once per ray: what it reads of the
/// hierarchy is loaded once, not at every leaf.
template <bool Count, bool Simd, LeafLayout Leaf, int W, bool Cull = true>
struct LeafTest {
  static constexpr bool Boxes = Leaf != LeafLayout::refs;
  const BvhOf<W>& bvh;
  const SegmentRef* leaf_refs;  ///< the paper's leaves
  const uint8_t* records;       ///< boxed leaves
  const Curve* curves;
  unsigned largest_leaf;
  bool wide;  ///< boxed leaves tested in one 16-lane step (uses_leaf_tests16)

  LeafTest(const BvhOf<W>& b, bool tests16)
      : bvh(b), leaf_refs(b.leaf_refs.data()), records(b.leaf_records.data()), curves(b.curves->data()),
        largest_leaf(b.largest_leaf), wide(uses_leaf_tests16(b, Simd, tests16)) {}

  /// The leaf `ref`; `frame` is a boxed leaf's ray in its box (unused by the
  /// paper's leaves).
  [[gnu::always_inline]] void operator()(NodeRef ref, const ChildFrame& frame, const RayPrecomp& r, float tfar,
                                         Hit& hit, TraversalCounters& counters) const {
    if constexpr (Count) {
      ++counters.visits_leaf;
      counters.segment_tests += ref.leaf_count();
    }
    const unsigned count = ref.leaf_count();
    // A boxed leaf's record: its 32-bit references (at any byte, so read by
    // memcpy), then its codes.
    const uint8_t* refs32 = nullptr;
    const uint8_t* codes = nullptr;
    if constexpr (Boxes) {
      refs32 = records + leaf_record_offset(Leaf, ref);
      codes = refs32 + sizeof(SegmentRef32) * count;  // leaf_codes_offset, from what is at hand
    }
    auto ref_at = [&](unsigned k) __attribute__((always_inline)) {
      if constexpr (Boxes) {
        SegmentRef32 s;
        std::memcpy(&s, refs32 + sizeof s * k, sizeof s);
        return s.ref();
      } else {
        return leaf_refs[ref.leaf_first() + k];
      }
    };
    auto test = [&](unsigned k) __attribute__((always_inline)) {
      const SegmentRef own = ref_at(k);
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
    // A fixed number, 4, 8 or 16, as the hierarchy's largest leaf needs: a
    // loop of the leaf's own count mispredicts its exit, and one of a count
    // known only at run time is not unrolled. The paper's leaves read past
    // their own references into the next leaf's (or the padding after the
    // last, kLeafRefPadding); past a boxed leaf's lie its codes, so its
    // loads leave those lanes out (curve 0 is asked for instead).
    auto prefetch_curves = [&]<unsigned N>() __attribute__((always_inline)) {
      if constexpr (Boxes) {
        alignas(32) uint32_t curve[16];
#if defined(__AVX2__)
        const __m256i n = _mm256_set1_epi32(int(count));
        for (unsigned h = 0; h < (N + 7) / 8; ++h) {
          const __m256i lane = _mm256_setr_epi32(8 * h, 8 * h + 1, 8 * h + 2, 8 * h + 3, 8 * h + 4, 8 * h + 5,
                                                 8 * h + 6, 8 * h + 7);
          const __m256i v = _mm256_maskload_epi32(reinterpret_cast<const int*>(refs32) + 8 * h,
                                                  _mm256_cmpgt_epi32(n, lane));
          _mm256_store_si256(reinterpret_cast<__m256i*>(curve) + h, _mm256_srli_epi32(v, 5));
        }
#else
        for (unsigned k = 0; k < N; ++k) curve[k] = k < count ? uint32_t(ref_at(k).curve()) : 0;
#endif
        for (unsigned k = 0; k < N; ++k) __builtin_prefetch(curves + curve[k]);
      } else {
        for (unsigned k = 0; k < N; ++k) __builtin_prefetch(curves + leaf_refs[ref.leaf_first() + k].curve());
      }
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
      alignas(32) float entry[16];
      // Every leaf in one step where wide, also those of 8 or fewer (a branch
      // on the count did not pay, docs/performance.md).
      const unsigned todo = wide ? leaf_mask16<Leaf>(codes, count, as_leaf_ray(frame), r.ray.tnear, tfar, entry)
                                 : leaf_mask<Leaf, Simd>(codes, count, as_leaf_ray(frame), r.ray.tnear, tfar, entry);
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

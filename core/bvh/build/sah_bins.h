// The SAH bins of an object split (Wald 2007): each primitive's box goes to the
// bin of its centroid on every axis, in one pass; bins of partial ranges merge.
#pragma once

#if defined(__SSE4_1__)
#include <smmintrin.h>
#endif

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "core/bvh/build/build_context.h"

namespace hb::build {

/// Per-axis SAH bins: the first `count` bins' bounds and primitive counts. A
/// bin's bounds are two rows of four floats (x, y, z and a lane the SSE
/// binning fills with anything), so one SSE min and one max extend it; they
/// grow as Box3f::extend's, bit for bit.
struct Bins {
  unsigned count;
  alignas(16) float lo[3][kMaxBins][4];
  alignas(16) float hi[3][kMaxBins][4];
  uint32_t n[3][kMaxBins];

  explicit Bins(unsigned c) : count(c) {
    constexpr float inf = std::numeric_limits<float>::infinity();
    for (int axis = 0; axis < 3; ++axis)
      for (unsigned k = 0; k < count; ++k) {
        std::fill_n(lo[axis][k], 4, inf);
        std::fill_n(hi[axis][k], 4, -inf);
        n[axis][k] = 0;
      }
  }
  Box3f box(int axis, unsigned k) const {
    const float *l = lo[axis][k], *h = hi[axis][k];
    return {{l[0], l[1], l[2]}, {h[0], h[1], h[2]}};
  }
  /// Adds b to bin k of the axis (the scalar reference of the SSE binning).
  void add(int axis, int k, const Box3f& b) {
    float *l = lo[axis][k], *h = hi[axis][k];
    for (int c = 0; c < 3; ++c) {
      l[c] = std::min(l[c], b.lower[c]);
      h[c] = std::max(h[c], b.upper[c]);
    }
    ++n[axis][k];
  }
  void merge(const Bins& o) {
    for (int axis = 0; axis < 3; ++axis)
      for (unsigned k = 0; k < count; ++k) {
        for (int c = 0; c < 3; ++c) {
          lo[axis][k][c] = std::min(lo[axis][k][c], o.lo[axis][k][c]);
          hi[axis][k][c] = std::max(hi[axis][k][c], o.hi[axis][k][c]);
        }
        n[axis][k] += o.n[axis][k];
      }
  }
};

#if defined(__SSE4_1__)
// Its loads take lower.xyz from the box's first 16 bytes and upper.xyz from bytes 8 … 24.
static_assert(sizeof(Box3f) == 24 && offsetof(Box3f, upper) == 12);
/// bin_boxes with SSE: one min and one max per bin and axis, the same bits.
/// It also fills bin 0 of a dead axis, which object_split's sweep never reads.
template <class BoxOf>
void bin_boxes_sse(uint32_t b, uint32_t e, BoxOf box_of, const Box3f& cb, const float* scale, Bins& acc) {
  const int last_bin = int(acc.count) - 1;
  const __m128 origin = _mm_setr_ps(cb.lower.x, cb.lower.y, cb.lower.z, 0.0f);
  const __m128 per_unit = _mm_setr_ps(scale[0], scale[1], scale[2], 0.0f);
  const __m128i top = _mm_set1_epi32(last_bin);
  for (uint32_t i = b; i < e; ++i) {
    const Box3f& box = box_of(i);
    const __m128 lo = _mm_loadu_ps(&box.lower.x);  // lower x y z, upper x
    const __m128 t = _mm_loadu_ps(&box.lower.z);   // lower z, upper x y z
    const __m128 hi = _mm_shuffle_ps(t, t, _MM_SHUFFLE(3, 3, 2, 1));
    const __m128 c = _mm_mul_ps(_mm_add_ps(lo, hi), _mm_set1_ps(0.5f));  // Box3f::center
    // int() truncates as cvttps does; out of range both give INT_MIN, clamped to bin 0.
    __m128i k = _mm_cvttps_epi32(_mm_mul_ps(_mm_sub_ps(c, origin), per_unit));
    k = _mm_min_epi32(_mm_max_epi32(k, _mm_setzero_si128()), top);
    alignas(16) int bin[4];
    _mm_store_si128(reinterpret_cast<__m128i*>(bin), k);
    for (int axis = 0; axis < 3; ++axis) {
      // _mm_min_ps(new, old) is new < old ? new : old, std::min(old, new)'s
      // choice even for NaN and signed zeros; likewise max.
      float *l = acc.lo[axis][bin[axis]], *h = acc.hi[axis][bin[axis]];
      _mm_store_ps(l, _mm_min_ps(lo, _mm_load_ps(l)));
      _mm_store_ps(h, _mm_max_ps(hi, _mm_load_ps(h)));
      ++acc.n[axis][bin[axis]];
    }
  }
}
#endif

/// Adds box_of(i) for i in [b, e) to the bin of its centroid on every live
/// axis (centroids within cb, scale[axis] bins per unit); the scalar
/// reference, or bin_boxes_sse where simd asks for it.
template <class BoxOf>
void bin_boxes(uint32_t b, uint32_t e, BoxOf box_of, const Box3f& cb, const float* scale, const bool* live,
               bool simd, Bins& acc) {
  const int last_bin = int(acc.count) - 1;
#if defined(__SSE4_1__)
  if (simd) {
    bin_boxes_sse(b, e, box_of, cb, scale, acc);
    return;
  }
#else
  (void)simd;
#endif
  for (uint32_t i = b; i < e; ++i) {
    const Box3f box = box_of(i);
    const Vec3f c = box.center();
    for (int axis = 0; axis < 3; ++axis) {
      if (!live[axis]) continue;
      acc.add(axis, std::clamp(int((c[axis] - cb.lower[axis]) * scale[axis]), 0, last_bin), box);
    }
  }
}

}  // namespace hb::build

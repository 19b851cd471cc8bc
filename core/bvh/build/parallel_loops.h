// The builder's loops over a range of primitives: serial below a threshold,
// TBB reductions above it. Near the root a split reads every primitive before
// any subtree task exists to share the work, so it would otherwise run on one
// thread. Every reduction the builder passes is exact (min and max of boxes,
// counts, an argmin with ties to the lower index), so the result is the
// serial loop's bit for bit however TBB chunks and joins it.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cstdint>

#include "core/math/vec.h"

namespace hb::build {

struct ParallelLoops {
  /// Ranges of at least this many primitives run in parallel.
  uint32_t threshold;

  /// Chunks of at most this many primitives.
  static constexpr uint32_t kGrain = 2048;
  /// kGrain, or less for ranges a test made parallel at a few hundred
  /// primitives, so that they too are cut into many chunks.
  static uint32_t grain(uint32_t begin, uint32_t end) { return std::clamp((end - begin) / 16, 1u, kGrain); }

  /// body(b, e, acc) folds primitives [b, e) into acc; join(x, y) merges two
  /// partial results of adjacent ranges, x before y.
  template <class T, class Body, class Join>
  T reduce(uint32_t begin, uint32_t end, T init, Body body, Join join) const {
    if (end - begin < threshold) {
      body(begin, end, init);
      return init;
    }
    return tbb::parallel_reduce(
        tbb::blocked_range<uint32_t>(begin, end, grain(begin, end)), init,
        [&](const tbb::blocked_range<uint32_t>& r, T acc) {
          body(r.begin(), r.end(), acc);
          return acc;
        },
        join);
  }

  static Box3f joined(Box3f x, const Box3f& y) {
    x.extend(y);
    return x;
  }
  /// The union of box_of(i) over [begin, end).
  template <class BoxOf>
  Box3f union_of(uint32_t begin, uint32_t end, BoxOf box_of) const {
    return reduce(
        begin, end, Box3f{},
        [&](uint32_t b, uint32_t e, Box3f& acc) {
          for (uint32_t i = b; i < e; ++i) acc.extend(box_of(i));
        },
        joined);
  }

  /// body(i, end of i's chunk) for each i of [begin, end).
  template <class Body>
  void for_each(uint32_t begin, uint32_t end, Body body) const {
    if (end - begin < threshold) {
      for (uint32_t i = begin; i < end; ++i) body(i, end);
      return;
    }
    tbb::parallel_for(tbb::blocked_range<uint32_t>(begin, end, grain(begin, end)),
                      [&](const tbb::blocked_range<uint32_t>& r) {
      for (uint32_t i = r.begin(); i < r.end(); ++i) body(i, r.end());
    });
  }
};

}  // namespace hb::build

// The exact counters of a counting traversal: what the harness, the results
// and the variants' interface need, without the kernels.
#pragma once

#include <cstdint>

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

}  // namespace hb

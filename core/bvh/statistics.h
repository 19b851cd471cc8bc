// Statistics beside every build (in the manner of Embree's bvh_statistics):
// node counts per layout, depth and SAH cost, read off the finished arrays.
#pragma once

#include <cstdint>

#include "core/bvh/bvh.h"
#include "core/bvh/split_policy.h"

namespace hb {

struct BvhStatistics {
  uint64_t aabb_nodes = 0, quant_nodes = 0, obb_nodes = 0, leaves = 0;
  uint64_t primitives = 0;  ///< segment references in leaves
  unsigned depth = 0;       ///< nodes on the longest root-to-leaf path, the leaf included
  /// SAH cost of the tree as stored, relative to the root box: Σ over inner
  /// nodes of C_node · A(node) / A(root) + Σ over leaves of C_prim · n · A(leaf) / A(root),
  /// with A the half area of the box the parent stores (decoded, or the OBB).
  double sah_cost = 0;
};

template <int W>
BvhStatistics compute_statistics(const BvhOf<W>& bvh, const SahCosts& costs = {});

}  // namespace hb

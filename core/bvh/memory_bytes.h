// A structure's memory by category, the figure every variant reports (ours
// from the arrays traversal reads, Embree's from its allocations).
#pragma once

#include <cstdint>

namespace hb {

/// Bytes by category (Figure 4's colours), all read by traversal.
struct MemoryBytes {
  uint64_t aabb = 0;    ///< AABB node array
  uint64_t quant = 0;   ///< quantized node arrays
  uint64_t obb = 0;     ///< OBB node array
  uint64_t leaf = 0;    ///< segment references (the leaves), and boxed leaves' codes
  uint64_t curves = 0;  ///< the curves, 64 B each, and their model indices, 4 B each
  /// A hierarchy whose split by node type is not known (Embree's): all of it
  /// here, the four node categories above left at 0. Ours keep this 0.
  uint64_t bvh_unsplit = 0;
  uint64_t total() const { return aabb + quant + obb + leaf + curves + bvh_unsplit; }
};

/// Adds `count` nodes of a layout to the category the layout names
/// (Node::kMemoryCategory), at their size.
template <class Node>
void add_nodes(MemoryBytes& m, uint64_t count) {
  m.*Node::kMemoryCategory += count * sizeof(Node);
}

}  // namespace hb

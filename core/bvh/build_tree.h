// The builder's output, before any layout: W-wide inner nodes whose children
// are either inner nodes or leaves (runs of primitives), each child with its
// world AABB and, where the builder chose oriented bounds, its OBB (kept
// apart, for the oriented nodes only). A node layout (node_writer.h) turns
// this into the arrays traversal reads.
#pragma once

#include <tbb/concurrent_vector.h>

#include <cstdint>
#include <vector>

#include "core/bvh/node_ref.h"
#include "core/curve/segment.h"
#include "core/math/vec.h"

namespace hb {

/// An OBB: a box in the coordinates of an orthonormal frame.
struct OrientedBox {
  Frame frame;
  Box3f box;  ///< in frame coordinates
};

struct BuildChild {
  bool leaf = false;
  uint32_t index = 0;  ///< inner: index of the BuildNode; leaf: first primitive
  uint32_t count = 0;  ///< primitives below this child
  Box3f aabb;          ///< world bounds of the child's primitives
};

/// An inner node: its children are child_count consecutive entries of
/// BuildTree::children (and, oriented, of BuildTree::obbs), so a 4-wide tree
/// holds four per node, not kMaxWidth: the build's peak is part of its cost.
struct BuildNode {
  bool oriented = false;  ///< children's bounds are OBBs (else AABBs)
  uint8_t child_count = 0;
  uint32_t first = 0;     ///< index of the first child in BuildTree::children
  uint32_t obbs = 0;      ///< oriented: index of the first child's OBB in BuildTree::obbs
};

struct BuildTree {
  /// Inner nodes in the order parallel subtree tasks made them, which depends
  /// on scheduling; the tree they describe does not, and a layout numbers its
  /// nodes depth first from the root. Elements never move as the list grows,
  /// so tasks append to it in place (no per-subtree lists merged and copied).
  tbb::concurrent_vector<BuildNode> nodes;
  tbb::concurrent_vector<BuildChild> children;  ///< every node's children, a run per node
  tbb::concurrent_vector<OrientedBox> obbs;     ///< the OBBs of oriented nodes' children, a run per node
  std::vector<SegmentRef> prims;    ///< primitives in leaf order: a leaf is a range of this
  BuildChild root;                  ///< the whole scene as a child: an inner node or one leaf

  const BuildChild& child(const BuildNode& n, int i) const { return children[n.first + i]; }
  const OrientedBox& obb(const BuildNode& n, int i) const { return obbs[n.obbs + i]; }
};

}  // namespace hb

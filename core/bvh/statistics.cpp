#include "core/bvh/statistics.h"

#include <cmath>

namespace hb {

namespace {

/// Half area of the box that OBB child i's unit-box map describes: each row of
/// the map is an axis divided by that axis's extent.
template <int W>
float obb_half_area(const OBBNode<W>& n, int i) {
  float e[3];
  for (int r = 0; r < 3; ++r) {
    float len = std::sqrt(n.m[r][0][i] * n.m[r][0][i] + n.m[r][1][i] * n.m[r][1][i] + n.m[r][2][i] * n.m[r][2][i]);
    e[r] = len > 0.0f ? 1.0f / len : 0.0f;
  }
  return e[0] * e[1] + e[1] * e[2] + e[2] * e[0];
}

template <int W>
struct Walker {
  const BvhOf<W>& bvh;
  const SahCosts& costs;
  BvhStatistics s;

  unsigned walk(NodeRef ref, const Box3f& box, double area) {
    switch (ref.type()) {
      case NodeType::leaf:
        ++s.leaves;
        s.primitives += ref.leaf_count();
        s.sah_cost += costs.prim * ref.leaf_count() * area;
        return 1;
      case NodeType::empty:
        return 0;
      case NodeType::aabb: {
        ++s.aabb_nodes;
        s.sah_cost += costs.aabb_node * area;
        const AABBNode<W>& n = bvh.aabb_nodes[ref.index()];
        unsigned d = 0;
        for (int i = 0; i < W; ++i)
          if (!n.child[i].is_empty()) d = std::max(d, walk(n.child[i], n.box(i), n.box(i).half_area()));
        return d + 1;
      }
      case NodeType::quant: {
        const QuantNode<W>& n = bvh.quant_nodes[ref.index()];
        return walk_quant(n, area, [&](int i) { return decode_child_box(n, i, box); });
      }
      case NodeType::quant_framed: {
        const FramedQuantNode<W>& n = bvh.framed_quant_nodes[ref.index()];
        return walk_quant(n.q, area, [&](int i) { return decode_child_box(n, i); });
      }
      case NodeType::obb:
        if (!bvh.quant_obb_nodes.empty()) return walk_quant_obb(bvh.quant_obb_nodes[ref.index()], area);
        return walk_obb(bvh.obb_nodes[ref.index()], area);
      case NodeType::obb4:
        return walk_obb(bvh.obb4_nodes[ref.index()], area);
    }
    return 0;
  }

  /// A quantized node, its child boxes as `decode(i)` gives them.
  template <class Decode>
  unsigned walk_quant(const QuantNode<W>& n, double area, Decode decode) {
    ++s.quant_nodes;
    s.sah_cost += costs.aabb_node * area;
    unsigned d = 0;
    for (int i = 0; i < W; ++i) {
      if (n.child[i].is_empty()) continue;
      const Box3f b = decode(i);
      d = std::max(d, walk(n.child[i], b, b.half_area()));
    }
    return d + 1;
  }

  template <int N>
  unsigned walk_obb(const OBBNode<N>& n, double area) {
    ++s.obb_nodes;
    s.sah_cost += costs.obb_node * area;
    unsigned d = 0;
    for (int i = 0; i < N; ++i)
      if (!n.child[i].is_empty()) d = std::max(d, walk(n.child[i], Box3f{}, obb_half_area(n, i)));
    return d + 1;
  }

  /// A quantized OBB node, its children's boxes as decoded (in its frame).
  unsigned walk_quant_obb(const QuantOBBNode<W>& n, double area) {
    ++s.obb_nodes;
    s.sah_cost += costs.obb_node * area;
    unsigned d = 0;
    for (int i = 0; i < W; ++i)
      if (!n.q.q.child[i].is_empty())
        d = std::max(d, walk(n.q.q.child[i], Box3f{}, decode_child_box(n, i).half_area()));
    return d + 1;
  }
};

}  // namespace

template <int W>
BvhStatistics compute_statistics(const BvhOf<W>& bvh, const SahCosts& costs) {
  Walker<W> w{bvh, costs, {}};
  double root_area = bvh.root_box.half_area();
  w.s.depth = w.walk(bvh.root, bvh.root_box, root_area);
  if (root_area > 0) w.s.sah_cost /= root_area;
  return w.s;
}

template BvhStatistics compute_statistics(const Bvh&, const SahCosts&);
template BvhStatistics compute_statistics(const Bvh8&, const SahCosts&);

}  // namespace hb

// Single-ray closest-hit traversal of every layout (Section 3.4): nearest
// child first, dispatch on the child reference's type, the stack carrying the
// decoded box a quantized node needs as its frame; leaves run the reference
// line-piece test with 2^(L−s) pieces per segment. Counting is a template
// flag of the same code, so the timed traversal pays nothing for it.
#pragma once

#include <cstdint>

#include "core/bvh/bvh.h"
#include "core/intersect/line_pieces.h"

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
};

namespace detail {

/// Slack on the far slab distance: three ulps' worth (pbrt's gamma(3)) keeps
/// the box test conservative against rounding in the distances.
inline constexpr float kSlabSlack = 1.0f + 2.0f * 3.0f * 0x1p-24f;

/// Ray against a box given per-axis distances; NaN from 0·∞ (a ray in a slab's
/// plane) is dropped by the argument order of min/max, which is conservative.
inline bool slab(float t0x, float t1x, float t0y, float t1y, float t0z, float t1z, float tnear, float tfar,
                 float& entry) {
  float lo = std::max(std::max(tnear, std::min(t0x, t1x)), std::max(std::min(t0y, t1y), std::min(t0z, t1z)));
  float hi = std::min(std::min(tfar, std::max(t0x, t1x)), std::min(std::max(t0y, t1y), std::max(t0z, t1z)));
  entry = lo;
  return lo <= hi * kSlabSlack || lo <= hi;
}

inline bool slab_box(const RayPrecomp& r, const Box3f& b, float tfar, float& entry) {
  const Vec3f o = r.ray.org, id = r.inv_dir;
  return slab((b.lower.x - o.x) * id.x, (b.upper.x - o.x) * id.x, (b.lower.y - o.y) * id.y,
              (b.upper.y - o.y) * id.y, (b.lower.z - o.z) * id.z, (b.upper.z - o.z) * id.z, r.ray.tnear, tfar,
              entry);
}

struct StackEntry {
  NodeRef ref;
  float entry;  ///< distance at which the ray enters the child's box
  Box3f box;    ///< the child's axis-aligned box (a quantized node's frame)
};

}  // namespace detail

inline constexpr int kTraversalStackSize = 256;

/// Closest hit of one ray. `hit` comes in as the best so far (usually none).
template <bool Count>
void traverse(const Bvh& bvh, const RayPrecomp& r, Hit& hit, TraversalCounters& counters) {
  using detail::StackEntry;
  if (bvh.root.is_empty() || !r.valid()) return;
  const Curve* curves = bvh.curves->data();
  StackEntry stack[kTraversalStackSize];
  int sp = 0;
  stack[sp++] = {bvh.root, r.ray.tnear, bvh.root_box};

  // Children that passed the box test, sorted near to far before pushing.
  StackEntry found[4];
  while (sp > 0) {
    const StackEntry cur = stack[--sp];
    const float tfar = std::min(r.ray.tfar, hit.t);
    if (cur.entry > tfar) continue;  // a closer hit was found meanwhile
    int nfound = 0;
    switch (cur.ref.type()) {
      case NodeType::aabb: {
        if constexpr (Count) ++counters.visits_aabb;
        const AABBNode4& n = bvh.aabb_nodes[cur.ref.index()];
        for (int i = 0; i < 4; ++i) {
          if (n.child[i].is_empty()) continue;
          Box3f b = n.box(i);
          float entry;
          if (detail::slab_box(r, b, tfar, entry)) found[nfound++] = {n.child[i], entry, b};
        }
        break;
      }
      case NodeType::quant: {
        if constexpr (Count) ++counters.visits_quant;
        const QuantNode4& n = bvh.quant_nodes[cur.ref.index()];
        for (int i = 0; i < 4; ++i) {
          if (n.child[i].is_empty()) continue;
          Box3f b = decode_child_box(n, i, cur.box);
          float entry;
          if (detail::slab_box(r, b, tfar, entry)) found[nfound++] = {n.child[i], entry, b};
        }
        break;
      }
      case NodeType::obb: {
        if constexpr (Count) ++counters.visits_obb;
        const OBBNode4& n = bvh.obb_nodes[cur.ref.index()];
        const Vec3f o = r.ray.org, d = r.ray.dir;
        for (int i = 0; i < 4; ++i) {
          if (n.child[i].is_empty()) continue;
          // The ray in the child's unit-box space: o' = M·o + T, d' = M·d.
          float oo[3], idd[3];
          for (int k = 0; k < 3; ++k) {
            oo[k] = n.m[k][0][i] * o.x + n.m[k][1][i] * o.y + n.m[k][2][i] * o.z + n.m[k][3][i];
            idd[k] = 1.0f / (n.m[k][0][i] * d.x + n.m[k][1][i] * d.y + n.m[k][2][i] * d.z);
          }
          float entry;
          if (detail::slab(-oo[0] * idd[0], (1.0f - oo[0]) * idd[0], -oo[1] * idd[1], (1.0f - oo[1]) * idd[1],
                           -oo[2] * idd[2], (1.0f - oo[2]) * idd[2], r.ray.tnear, tfar, entry))
            found[nfound++] = {n.child[i], entry, Box3f{}};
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
          unsigned pieces = intersect_segment(r, curves[refs[k].curve()], refs[k], bvh.levels, hit);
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
    for (int i = nfound - 1; i >= 0; --i) stack[sp++] = found[i];
  }
}

}  // namespace hb

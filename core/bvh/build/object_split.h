// The binned object split: the cheapest plane between SAH bins of centroids,
// over world boxes (AABB children) or boxes in a hair-space frame (Section 3.2).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>

#include "core/bvh/build/build_context.h"
#include "core/bvh/build/sah_bins.h"
#include "core/bvh/build/split.h"

namespace hb::build {

/// The bin of a box's centroid along the split's axis: object_split's binning,
/// so that apply() partitions by the very bins the SAH was judged on.
inline int bin_of(const Split& s, const Box3f& box, unsigned bins) {
  float c = box.center()[s.axis];
  float lo = s.centroids.lower[s.axis], ext = s.centroids.upper[s.axis] - lo;
  int b = int((c - lo) * (float(bins) * 0.99999f / ext));
  return std::clamp(b, 0, int(bins) - 1);
}

/// Binned object split over box_of(i), i in [begin, end) (world boxes or the
/// context's scratch boxes), costed with node_cost for the node itself.
template <class BoxOf>
Split object_split(const BuildContext& ctx, uint32_t begin, uint32_t end, BoxOf box_of, Split::Kind kind,
                   float node_cost, float parent_area) {
  const unsigned bins_n = ctx.bins;
  Split best;
  best.kind = kind;
  const Box3f cb = ctx.loops.reduce(
      begin, end, Box3f{},
      [&](uint32_t b, uint32_t e, Box3f& acc) {
        for (uint32_t i = b; i < e; ++i) acc.extend(box_of(i).center());
      },
      ParallelLoops::joined);
  best.centroids = cb;
  // One pass bins every axis (the boxes are read once, not once per axis);
  // the bin of a box is bin_of's, so apply() partitions by the same bins.
  float scale[3];
  bool live[3];
  for (int axis = 0; axis < 3; ++axis) {
    float ext = cb.upper[axis] - cb.lower[axis];
    live[axis] = ext > 0.0f;
    scale[axis] = live[axis] ? float(bins_n) * 0.99999f / ext : 0.0f;
  }
  if (!live[0] && !live[1] && !live[2]) {
    best.kind = Split::none;
    return best;
  }
  const Bins bins = ctx.loops.reduce(
      begin, end, Bins(bins_n),
      [&](uint32_t b, uint32_t e, Bins& acc) { bin_boxes(b, e, box_of, cb, scale, live, ctx.cfg.simd_bins, acc); },
      [](Bins x, const Bins& y) {
        x.merge(y);
        return x;
      });
  const auto& bin_n = bins.n;
  for (int axis = 0; axis < 3; ++axis) {
    if (!live[axis]) continue;
    // Sweep: right_cost[k] = A(bins k..B−1) · N(bins k..B−1).
    std::array<float, kMaxBins> right_cost{};
    Box3f acc;
    uint32_t n = 0;
    for (int k = int(bins_n) - 1; k > 0; --k) {
      acc.extend(bins.box(axis, k));
      n += bin_n[axis][k];
      right_cost[k] = acc.half_area() * float(n);
    }
    acc = Box3f{};
    n = 0;
    for (unsigned k = 1; k < bins_n; ++k) {
      acc.extend(bins.box(axis, unsigned(k - 1)));
      n += bin_n[axis][k - 1];
      if (n == 0 || n == end - begin) continue;
      float cost = node_cost * parent_area + ctx.cfg.costs.prim * (acc.half_area() * float(n) + right_cost[k]);
      if (cost < best.cost) {
        best.cost = cost;
        best.axis = axis;
        best.pos = int(k);
      }
    }
  }
  if (best.cost == kInf) best.kind = Split::none;
  return best;
}

}  // namespace hb::build

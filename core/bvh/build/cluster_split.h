// Similar-orientation clustering (Woop et al. 2014): a random primitive and the
// one most misaligned with it seed two clusters; every primitive joins the seed
// it is more aligned with. The cost takes each cluster's bounds in its seed's
// hair space.
#pragma once

#include <cmath>
#include <cstdint>

#include "core/bvh/build/build_context.h"
#include "core/bvh/build/split.h"

namespace hb::build {

/// 1 when direction d is more aligned with db than with da (ties to da).
inline int in_second_cluster(Vec3f da, Vec3f db, Vec3f d) {
  return std::abs(dot(db, d)) > std::abs(dot(da, d)) ? 1 : 0;
}

inline Split cluster_split(const BuildContext& ctx, uint32_t begin, uint32_t end, Rng& rng, float parent_area) {
  const std::vector<BuildPrim>& prims = ctx.prims;
  Split s;
  const Vec3f da = prims[begin + rng.below(end - begin)].dir;
  // The first primitive most misaligned with da: (|cos|, index), least.
  struct Worst {
    float a = kInf;
    uint32_t i = 0;
  };
  const Worst worst = ctx.loops.reduce(
      begin, end, Worst{kInf, begin},
      [&](uint32_t b, uint32_t e, Worst& acc) {
        for (uint32_t i = b; i < e; ++i) {
          float a = std::abs(dot(da, prims[i].dir));
          if (a < acc.a) acc = {a, i};
        }
      },
      [](const Worst& x, const Worst& y) { return y.a < x.a ? y : x; });
  const Vec3f db = prims[worst.i].dir;
  s.frame[0] = Frame::from_z(da);
  s.frame[1] = Frame::from_z(db);
  struct Sides {
    Box3f box[2];
    uint32_t n[2] = {0, 0};
  };
  const Sides sides = ctx.loops.reduce(
      begin, end, Sides{},
      [&](uint32_t b, uint32_t e, Sides& acc) {
        for (uint32_t i = b; i < e; ++i) {
          int side = in_second_cluster(da, db, prims[i].dir);
          ctx.prefetch_curve(i, e);
          acc.box[side].extend(ctx.bounds_in(prims[i], s.frame[side]));
          ++acc.n[side];
        }
      },
      [](Sides x, const Sides& y) {
        for (int k = 0; k < 2; ++k) {
          x.box[k].extend(y.box[k]);
          x.n[k] += y.n[k];
        }
        return x;
      });
  if (sides.n[0] == 0 || sides.n[1] == 0) return s;
  s.kind = Split::cluster;
  s.side_box[0] = sides.box[0];
  s.side_box[1] = sides.box[1];
  s.cost = ctx.cfg.costs.obb_node * parent_area +
           ctx.cfg.costs.prim * (sides.box[0].half_area() * float(sides.n[0]) +
                                 sides.box[1].half_area() * float(sides.n[1]));
  return s;
}

}  // namespace hb::build

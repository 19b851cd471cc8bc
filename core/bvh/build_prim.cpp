#include "core/bvh/build_prim.h"

#include <tbb/parallel_for.h>

#include <cmath>

namespace hb {

std::vector<BuildPrim> make_build_prims(const std::vector<Curve>& curves, std::span<const SegmentRef> refs) {
  std::vector<BuildPrim> prims(refs.size());
  tbb::parallel_for(size_t(0), refs.size(), [&](size_t i) {
    BuildPrim& p = prims[i];
    p.ref = refs[i];
    const Curve& c = curves[refs[i].curve()];
    p.box = segment_bounds_in(c, refs[i], Frame{});
    Vec3f d = dominant_direction(segment_curve(c, refs[i]));
    float len = length(d);
    p.dir = (len > 0.0f && std::isfinite(len)) ? d / len : Vec3f{0, 0, 1};
  });
  return prims;
}

}  // namespace hb

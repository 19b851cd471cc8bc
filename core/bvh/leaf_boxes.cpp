#include "core/bvh/leaf_boxes.h"

#include "core/bvh/build_prim.h"

namespace hb {

void encode_leaf_boxes(const std::vector<Curve>& curves, std::span<const SegmentRef> refs, const OrientedBox& f,
                       uint8_t* out) {
  const size_t n = refs.size();
  const Vec3f s = unit_scale(f.box);
  for (size_t k = 0; k < n; ++k) {
    // The segment's padded bounds in the frame, then in grid coordinates,
    // rounded outwards and widened by one code.
    const Box3f b = segment_bounds_in(curves[refs[k].curve()], refs[k], f.frame);
    for (int a = 0; a < 3; ++a) {
      const float lo = grid_coord((b.lower[a] - f.box.lower[a]) * s[a]);
      const float hi = grid_coord((b.upper[a] - f.box.lower[a]) * s[a]);
      out[a * n + k] = uint8_t(std::clamp(std::floor(lo) - 1.0f, 0.0f, 255.0f));
      out[(3 + a) * n + k] = uint8_t(std::clamp(std::ceil(hi) + 1.0f, 0.0f, 255.0f));
    }
  }
}

}  // namespace hb

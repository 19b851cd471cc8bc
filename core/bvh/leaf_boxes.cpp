#include "core/bvh/leaf_boxes.h"

#include <limits>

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

void encode_leaf_obbs(const std::vector<Curve>& curves, std::span<const SegmentRef> refs, const OrientedBox& f,
                      uint8_t* out) {
  const size_t n = refs.size();
  const Vec3f s = unit_scale(f.box);
  const Vec3f grid_scale = s * kLeafGridScale;  // grid units per frame unit, per axis
  uint8_t* out16 = out + kObbRotationBytes * n;
  auto put16 = [&](size_t i, float v) {
    const int16_t x = int16_t(std::clamp(v, -32768.0f, 32767.0f));
    std::memcpy(out16 + 2 * i, &x, sizeof x);
  };
  for (size_t k = 0; k < n; ++k) {
    // The segment's control points in the frame and its largest radius, the
    // points in grid coordinates.
    const Curve q = segment_points_in(curves[refs[k].curve()], refs[k], f.frame);
    const float radius = std::max(0.0f, max_radius(q));
    Vec3f g[4];
    for (int i = 0; i < 4; ++i) {
      const Vec3f local = q.cp[i].xyz();
      for (int a = 0; a < 3; ++a) g[i][a] = grid_coord((local[a] - f.box.lower[a]) * s[a]);
    }
    // The segment's own frame in the grid, z along c3 − c0: its x and y rows
    // coded in 8 bits, the third row their cross product as traversal decodes it.
    const Frame own = Frame::from_z(g[3] - g[0]);
    const Vec3f rows[2] = {own.vx, own.vy};
    for (unsigned j = 0; j < kObbRotationBytes; ++j)
      out[j * n + k] = uint8_t(int8_t(std::clamp(std::lround(rows[j / 3][j % 3] * kObbRotationScale), -127l, 127l)));
    float rot[3][3];
    detail::decode_obb_rotation(out, unsigned(n), unsigned(k), rot);
    for (int r = 0; r < 3; ++r) {
      float lo = std::numeric_limits<float>::infinity(), hi = -lo;
      for (const Vec3f& v : g) {
        const float x = (rot[r][0] * v.x + rot[r][1] * v.y) + rot[r][2] * v.z;
        lo = std::min(lo, x), hi = std::max(hi, x);
      }
      // The tube's half-width along the row (a ball of the radius is an
      // ellipsoid in the grid), and one grid unit of margin.
      const Vec3f w{rot[r][0] * grid_scale.x, rot[r][1] * grid_scale.y, rot[r][2] * grid_scale.z};
      const float half = radius * std::sqrt(dot(w, w)) * (1.0f + 0x1p-16f) + 1.0f;
      put16(r * n + k, std::floor((lo - half) * kObbBoundScale));
      put16((3 + r) * n + k, std::ceil((hi + half) * kObbBoundScale));
    }
  }
}

}  // namespace hb

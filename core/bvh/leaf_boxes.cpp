#include "core/bvh/leaf_boxes.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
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

namespace {

/// What both oriented layouts code per segment: its control points in the
/// grid and its largest radius.
struct GridSegment {
  Vec3f g[4];
  float radius;
};

GridSegment grid_segment(const Curve& c, SegmentRef ref, const OrientedBox& f, Vec3f s) {
  const Curve q = segment_points_in(c, ref, f.frame);
  GridSegment out;
  out.radius = std::max(0.0f, max_radius(q));
  for (int i = 0; i < 4; ++i) {
    const Vec3f local = q.cp[i].xyz();
    for (int a = 0; a < 3; ++a) out.g[i][a] = grid_coord((local[a] - f.box.lower[a]) * s[a]);
  }
  return out;
}

/// Segment k's 16-bit bounds along `rows` (as the tests decode them) into
/// out16: the hull of its points along each row, widened by the tube's
/// half-width along it (a ball of the radius is an ellipsoid in the grid)
/// and by one grid unit of margin (`unit[r]` the row's length), times
/// `to_code[r]`, rounded outwards.
void put_obb_bounds(const GridSegment& seg, Vec3f grid_scale, const float (&rows)[3][3], const float (&unit)[3],
                    const float (&to_code)[3], size_t n, size_t k, uint8_t* out16) {
  auto put16 = [&](size_t i, float v) {
    const int16_t x = int16_t(std::clamp(v, -32768.0f, 32767.0f));
    std::memcpy(out16 + 2 * i, &x, sizeof x);
  };
  for (int r = 0; r < 3; ++r) {
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    for (const Vec3f& v : seg.g) {
      const float x = (rows[r][0] * v.x + rows[r][1] * v.y) + rows[r][2] * v.z;
      lo = std::min(lo, x), hi = std::max(hi, x);
    }
    const Vec3f w{rows[r][0] * grid_scale.x, rows[r][1] * grid_scale.y, rows[r][2] * grid_scale.z};
    const float half = seg.radius * std::sqrt(dot(w, w)) * (1.0f + 0x1p-16f) + unit[r];
    put16(r * n + k, std::floor((lo - half) * to_code[r]));
    put16((3 + r) * n + k, std::ceil((hi + half) * to_code[r]));
  }
}

}  // namespace

void encode_leaf_obbs(const std::vector<Curve>& curves, std::span<const SegmentRef> refs, const OrientedBox& f,
                      uint8_t* out) {
  const size_t n = refs.size();
  const Vec3f s = unit_scale(f.box);
  const Vec3f grid_scale = s * kLeafGridScale;  // grid units per frame unit, per axis
  for (size_t k = 0; k < n; ++k) {
    const GridSegment seg = grid_segment(curves[refs[k].curve()], refs[k], f, s);
    // The segment's own frame in the grid, z along c3 − c0: its x and y rows
    // coded in 8 bits, the third row their cross product as traversal decodes it.
    const Frame own = Frame::from_z(seg.g[3] - seg.g[0]);
    const Vec3f rows[2] = {own.vx, own.vy};
    for (unsigned j = 0; j < kObbRotationBytes; ++j)
      out[j * n + k] = uint8_t(int8_t(std::clamp(std::lround(rows[j / 3][j % 3] * kObbRotationScale), -127l, 127l)));
    float rot[3][3];
    detail::decode_obb_rotation(out, unsigned(n), unsigned(k), rot);
    // Rows of (about) unit length, bounds in 1/32 grid units.
    constexpr float unit[3] = {1.0f, 1.0f, 1.0f}, to_code[3] = {kObbBoundScale, kObbBoundScale, kObbBoundScale};
    put_obb_bounds(seg, grid_scale, rot, unit, to_code, n, k, out + kObbRotationBytes * n);
  }
}

void encode_leaf_axis_obbs(const std::vector<Curve>& curves, std::span<const SegmentRef> refs,
                           const OrientedBox& f, uint8_t* out) {
  const size_t n = refs.size();
  const Vec3f s = unit_scale(f.box);
  const Vec3f grid_scale = s * kLeafGridScale;
  for (size_t k = 0; k < n; ++k) {
    const GridSegment seg = grid_segment(curves[refs[k].curve()], refs[k], f, s);
    // The axis c3 − c0 in the grid, on the upper half of the octahedron
    // |a| + |b| + |c| = 2047 (a degenerate one along z).
    Vec3f z = seg.g[3] - seg.g[0];
    if (z.z < 0.0f) z = -z;
    const float l1 = std::fabs(z.x) + std::fabs(z.y) + z.z;
    long a = 0, b = 0;
    if (l1 > 0.0f && std::isfinite(l1)) {
      a = std::lround(z.x / l1 * float(kAxisScale)), b = std::lround(z.y / l1 * float(kAxisScale));
      // Rounding may overshoot the octahedron by one: the larger steps back.
      while (std::abs(a) + std::abs(b) > kAxisScale) {
        long& m = std::abs(a) >= std::abs(b) ? a : b;
        m -= m > 0 ? 1 : -1;
      }
    }
    out[k] = uint8_t(a & 0xFF);
    out[n + k] = uint8_t(b & 0xFF);
    out[2 * n + k] = uint8_t(((a >> 8) & 0xF) | ((b >> 8) & 0xF) << 4);
    float rows[3][3];
    detail::axis_obb_integer_rows(out, unsigned(n), unsigned(k), rows);
    float unit[3], to_code[3];
    for (int r = 0; r < 3; ++r) {
      unit[r] = std::sqrt(rows[r][0] * rows[r][0] + rows[r][1] * rows[r][1] + rows[r][2] * rows[r][2]);
      to_code[r] = 1.0f / detail::kAxisBoundToRow[r];
    }
    put_obb_bounds(seg, grid_scale, rows, unit, to_code, n, k, out + kAxisRotationBytes * n);
  }
}

}  // namespace hb

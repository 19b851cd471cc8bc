// Boxed leaves, our extension beside the paper's layouts: every segment of a
// leaf gets a box in the leaf's frame, the box its parent node tests for the
// leaf (axis aligned under AABB and quantized nodes, oriented under OBB
// nodes). A leaf visit tests all its segments' boxes at once and loads only
// the curves whose box the ray enters. Three kinds (LeafLayout):
//   boxes      an 8-bit axis-aligned box in the leaf's grid, 6 bytes per segment;
//   obbs       an oriented box: the first two rows of an 8-bit rotation (the
//              segment's own frame in the grid; the third row is their cross
//              product) and 16-bit bounds in it, 18 bytes per segment, as
//              Embree's curve leaves keep one per curve (curveNi.h);
//   axis_obbs  the same box coded by the segment's axis alone, two 12-bit
//              coordinates on the octahedron; the other two rows follow from
//              it in integer arithmetic (a tube's box needs no turn about its
//              axis), 15 bytes per segment.
//
// The grid: a frame's unit coordinate u (0 … 1 across the parent's box) is
// g = 251·u + 2, so codes 0 … 255 reach 2/251 beyond the box on either side.
// Each segment's padded bounds are rounded outwards and widened by one code
// more: a margin of 1/251 of the frame that absorbs the difference between
// the encoder's map of the segment and traversal's map of the ray, which
// round differently (tests/variants checks the hits stay brute force's).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "core/bvh/build_tree.h"
#include "core/bvh/bvh.h"
#include "core/bvh/layout/child_test.h"

namespace hb {

inline constexpr float kLeafGridScale = 251.0f;
inline constexpr float kLeafGridOffset = 2.0f;
/// Oriented boxes: rotation entries are int8 / 127, bounds int16 / 32 grid units.
inline constexpr float kObbRotationScale = 127.0f;
inline constexpr float kObbBoundScale = 32.0f;
/// Oriented boxes: the bytes of the two stored rows, before the bounds.
inline constexpr unsigned kObbRotationBytes = 6;
/// Axis-coded oriented boxes: the axis z = (a, b, c) with a, b 12-bit
/// integers and c = 2047 − |a| − |b| ≥ 0 (the upper half of the octahedron
/// |x| + |y| + |z| = 2047; a box's axis has no sign), stored as the low bytes
/// of a, of b, and their high nibbles (3 bytes) before the bounds.
inline constexpr int kAxisScale = 2047;
inline constexpr unsigned kAxisRotationBytes = 3;
/// The bytes before an oriented layout's bounds.
inline constexpr unsigned obb_rotation_bytes(LeafLayout l) {
  return l == LeafLayout::axis_obbs ? kAxisRotationBytes : kObbRotationBytes;
}
static_assert(obb_rotation_bytes(LeafLayout::obbs) + 12 == leaf_code_bytes(LeafLayout::obbs) &&
              obb_rotation_bytes(LeafLayout::axis_obbs) + 12 == leaf_code_bytes(LeafLayout::axis_obbs));

/// 1 / extent of a box along each axis, extents widened so the map onto the
/// unit box stays invertible. OBB nodes' matrices (obb_to_unit_box) and the
/// frames of boxed leaves use this same map.
inline Vec3f unit_scale(const Box3f& b) {
  const Vec3f ext = b.extent();
  const float floor = b.largest_magnitude() * 0x1p-20f + 0x1p-100f;
  return {1.0f / std::max(ext.x, floor), 1.0f / std::max(ext.y, floor), 1.0f / std::max(ext.z, floor)};
}

/// The grid coordinate of unit coordinate u, and the grid direction of a
/// unit direction or the inverse grid direction of an inverse unit direction.
inline float grid_coord(float u) { return u * kLeafGridScale + kLeafGridOffset; }
inline float grid_dir(float unit_dir) { return unit_dir * kLeafGridScale; }
inline float grid_inv_dir(float inv_unit_dir) { return inv_unit_dir * (1.0f / kLeafGridScale); }

/// The leaf ray of an axis-aligned frame, the world box `b` the parent tests,
/// for leaves of layout Leaf (LeafRay: the inverse direction for axis-aligned
/// boxes, the direction for oriented ones). The scalar definition.
template <LeafLayout Leaf>
inline LeafRay leaf_ray_scalar(const RayPrecomp& r, const Box3f& b) {
  const Vec3f s = unit_scale(b);
  LeafRay l;
  for (int a = 0; a < 3; ++a) {
    l.o[a] = grid_coord((r.ray.org[a] - b.lower[a]) * s[a]);
    l.d[a] = oriented_leaf(Leaf) ? grid_dir(r.ray.dir[a] * s[a]) : grid_inv_dir(r.inv_dir[a] / s[a]);
  }
  return l;
}

#if defined(__SSE2__)
namespace detail {
/// leaf_ray_scalar of the box [lo, hi] given in lanes 0 … 2 (lane 3 is never
/// stored), the three axes at once: the same operations per lane (min and
/// max are exact), so the same bits (tests/core checks it).
template <LeafLayout Leaf>
[[gnu::always_inline]] inline LeafRay leaf_ray_lanes(const RayPrecomp& r, __m128 lo, __m128 hi) {
  static_assert(offsetof(RayPrecomp, inv_dir) == offsetof(RayPrecomp, inv_dir_len) + sizeof(float));
  auto xyz_after = [](const float* p) {  // the three floats after p, by a load within the struct
    const __m128 v = _mm_loadu_ps(p);
    return _mm_shuffle_ps(v, v, _MM_SHUFFLE(0, 3, 2, 1));
  };
  // unit_scale: 1 / max(extent, floor), floor from the largest |coordinate|.
  const __m128 sign = _mm_set1_ps(-0.0f);
  const __m128 a = _mm_max_ps(_mm_andnot_ps(sign, lo), _mm_andnot_ps(sign, hi));
  const __m128 m = _mm_max_ps(a, _mm_max_ps(_mm_shuffle_ps(a, a, _MM_SHUFFLE(1, 1, 1, 1)),
                                            _mm_shuffle_ps(a, a, _MM_SHUFFLE(2, 2, 2, 2))));
  const __m128 floor = _mm_add_ps(_mm_mul_ps(_mm_shuffle_ps(m, m, 0), _mm_set1_ps(0x1p-20f)), _mm_set1_ps(0x1p-100f));
  const __m128 s = _mm_div_ps(_mm_set1_ps(1.0f), _mm_max_ps(floor, _mm_sub_ps(hi, lo)));
  const __m128 o = _mm_add_ps(_mm_mul_ps(_mm_mul_ps(_mm_sub_ps(_mm_loadu_ps(&r.ray.org.x), lo), s),
                                         _mm_set1_ps(kLeafGridScale)),
                              _mm_set1_ps(kLeafGridOffset));
  const __m128 d = oriented_leaf(Leaf)
                       ? _mm_mul_ps(_mm_mul_ps(_mm_loadu_ps(&r.ray.dir.x), s), _mm_set1_ps(kLeafGridScale))
                       : _mm_mul_ps(_mm_div_ps(xyz_after(&r.inv_dir_len), s), _mm_set1_ps(1.0f / kLeafGridScale));
  alignas(16) float out[8];
  _mm_store_ps(out, o);
  _mm_store_ps(out + 4, d);
  return {{out[0], out[1], out[2]}, {out[4], out[5], out[6]}};
}
}  // namespace detail
#endif

/// leaf_ray_scalar, inlined where the parent's children are tested (an
/// out-of-line call on every boxed-leaf child costs instructions), the three
/// axes in one register.
template <LeafLayout Leaf>
[[gnu::always_inline]] inline LeafRay leaf_ray(const RayPrecomp& r, const Box3f& b) {
#if defined(__SSE2__)
  const __m128 lo = _mm_loadu_ps(&b.lower.x), hi = _mm_loadu_ps(&b.lower.z);  // by loads within the box
  return detail::leaf_ray_lanes<Leaf>(r, lo, _mm_shuffle_ps(hi, hi, _MM_SHUFFLE(0, 3, 2, 1)));
#else
  return leaf_ray_scalar<Leaf>(r, b);
#endif
}
/// The same of a quantized node's decoded child box i, from its lanes.
template <LeafLayout Leaf, int W>
[[gnu::always_inline]] inline LeafRay leaf_ray(const RayPrecomp& r, const DecodedBoxes<W>& b, int i) {
#if defined(__SSE2__)
  return detail::leaf_ray_lanes<Leaf>(r, _mm_setr_ps(b.b[0][i], b.b[1][i], b.b[2][i], 0.0f),
                                      _mm_setr_ps(b.b[3][i], b.b[4][i], b.b[5][i], 0.0f));
#else
  return leaf_ray_scalar<Leaf>(r, b.box(i));
#endif
}

/// The leaf rays of an OBB node's W children, from the rays in their unit
/// boxes, in place (lane by lane as grid_coord and grid_dir or grid_inv_dir);
/// lane i then reads as leaf_ray<Leaf>(u, i).
template <bool Simd, LeafLayout Leaf, int W>
[[gnu::always_inline]] inline void to_leaf_rays(UnitRays<W>& u) {
  constexpr bool oriented = oriented_leaf(Leaf);
  float(&d)[3][W] = oriented ? u.dir : u.inv_dir;
  constexpr float dscale = oriented ? kLeafGridScale : 1.0f / kLeafGridScale;
#if defined(__AVX2__)
  if constexpr (Simd && W == 8) {
    for (int a = 0; a < 3; ++a) {
      _mm256_store_ps(u.o[a], _mm256_add_ps(_mm256_mul_ps(_mm256_load_ps(u.o[a]), _mm256_set1_ps(kLeafGridScale)),
                                            _mm256_set1_ps(kLeafGridOffset)));
      _mm256_store_ps(d[a], _mm256_mul_ps(_mm256_load_ps(d[a]), _mm256_set1_ps(dscale)));
    }
    return;
  }
#endif
#if defined(__SSE2__)
  if constexpr (Simd && W == 4) {
    for (int a = 0; a < 3; ++a) {
      _mm_store_ps(u.o[a], _mm_add_ps(_mm_mul_ps(_mm_load_ps(u.o[a]), _mm_set1_ps(kLeafGridScale)),
                                      _mm_set1_ps(kLeafGridOffset)));
      _mm_store_ps(d[a], _mm_mul_ps(_mm_load_ps(d[a]), _mm_set1_ps(dscale)));
    }
    return;
  }
#endif
  for (int a = 0; a < 3; ++a)
    for (int i = 0; i < W; ++i)
      u.o[a][i] = grid_coord(u.o[a][i]), d[a][i] = oriented ? grid_dir(d[a][i]) : grid_inv_dir(d[a][i]);
}
template <LeafLayout Leaf, int W>
[[gnu::always_inline]] inline LeafRay leaf_ray(const UnitRays<W>& u, int i) {
  const float(&d)[3][W] = oriented_leaf(Leaf) ? u.dir : u.inv_dir;
  return {{u.o[0][i], u.o[1][i], u.o[2][i]}, {d[0][i], d[1][i], d[2][i]}};
}

/// Codes of segments refs[0 … n) in the frame `f` (an OBB; an AABB is one
/// with the identity frame), written structure of arrays: out[c·n + k] is
/// coordinate c (lower x, y, z, then upper x, y, z) of segment k.
void encode_leaf_boxes(const std::vector<Curve>& curves, std::span<const SegmentRef> refs, const OrientedBox& f,
                       uint8_t* out);

/// Oriented boxes of segments refs[0 … n) in the grid of frame `f`, written
/// structure of arrays: out[j·n + k] is entry j (row major) of the first two
/// rows of segment k's rotation (int8), then from out + 6n the int16 bounds,
/// lower x, y, z and upper x, y, z, at (c·n + k)·2 bytes. The rows are the
/// segment's own frame in the grid (z along c3 − c0); the third is the cross
/// product of the two as decoded (obb_third_row), and the bounds are taken
/// with the rotation as decoded, so they hold the segment whatever its rounding.
void encode_leaf_obbs(const std::vector<Curve>& curves, std::span<const SegmentRef> refs, const OrientedBox& f,
                      uint8_t* out);

/// The same as axis-coded boxes: out[j·n + k] the low byte of a (j = 0) and
/// of b (j = 1) and their high nibbles (j = 2, a's low), then from out + 3n
/// the int16 bounds along rows z, x, y as encode_leaf_obbs writes them, in
/// units of kAxisBoundToRow of the integer rows. The axis is the direction
/// of c3 − c0 in the grid.
void encode_leaf_axis_obbs(const std::vector<Curve>& curves, std::span<const SegmentRef> refs,
                           const OrientedBox& f, uint8_t* out);

/// Bit k set when the ray enters segment k's box closer than tfar: the
/// reference. `q` points at the leaf's 6·n codes. Where `entry` is given,
/// entry[k] is where the ray enters box k (for every k < n; the SIMD tests
/// write up to 16 floats).
inline unsigned leaf_box_mask_scalar(const uint8_t* q, unsigned n, const LeafRay& l, float tnear, float tfar,
                                     float* entry = nullptr) {
  unsigned mask = 0;
  for (unsigned k = 0; k < n; ++k) {
    auto t = [&](int c, int a) { return (float(q[c * n + k]) - l.o[a]) * l.d[a]; };
    float e;
    if (detail::slab(t(0, 0), t(3, 0), t(1, 1), t(4, 1), t(2, 2), t(5, 2), tnear, tfar, e)) mask |= 1u << k;
    if (entry) entry[k] = e;
  }
  return mask;
}

namespace detail {
/// The third row of an oriented box's rotation from the first two: their
/// cross product, in the operation order the SIMD test repeats lane by lane.
/// Of the stored integer rows (|entry| ≤ 127) every product and difference
/// is an integer below 2^24, so exact.
template <class T>
[[gnu::always_inline]] inline void obb_third_row(const T (&r0)[3], const T (&r1)[3], T (&r2)[3]) {
  r2[0] = r0[1] * r1[2] - r0[2] * r1[1];
  r2[1] = r0[2] * r1[0] - r0[0] * r1[2];
  r2[2] = r0[0] * r1[1] - r0[1] * r1[0];
}
/// Segment k's rotation in integer units: the two stored rows and their
/// cross product. Row r of the rotation is row r of these times kObbRowScale[r].
inline void obb_integer_rows(const uint8_t* q, unsigned n, unsigned k, float (&rows)[3][3]) {
  for (unsigned j = 0; j < kObbRotationBytes; ++j) rows[j / 3][j % 3] = float(int8_t(q[j * n + k]));
  obb_third_row(rows[0], rows[1], rows[2]);
}
inline constexpr float kObbRowScale[3] = {1.0f / kObbRotationScale, 1.0f / kObbRotationScale,
                                          1.0f / (kObbRotationScale * kObbRotationScale)};
/// A stored bound in row r's integer units: bound · kObbBoundToRow[r]
/// (1 / (kObbBoundScale · kObbRowScale[r]), exact: 127/32 and 127²/32). So the
/// tests take distances along the integer rows, t = (bound·κ − row·o) / (row·d),
/// which is (bound / 32 − m·o) / (m·d) for the rotation's row m, without
/// scaling either.
inline constexpr float kObbBoundToRow[3] = {kObbRotationScale / kObbBoundScale, kObbRotationScale / kObbBoundScale,
                                            kObbRotationScale * kObbRotationScale / kObbBoundScale};
/// Axis-coded boxes' rows in integer units, exact in float (no rounding for
/// the encoder and the tests to agree on): the axis z; x = z × e for the
/// coordinate axis e of the smaller of |a| and |b|, never zero (x = (0, c, −b)
/// or (−c, 0, a)); y = z × x. Their lengths reach 2047, 2895 and 5.93e6.
inline void axis_obb_integer_rows(const uint8_t* q, unsigned n, unsigned k, float (&rows)[3][3]) {
  const uint32_t hi = q[2 * n + k];
  const float a = float(int32_t(uint32_t(q[k]) << 20 | hi << 28) >> 20);
  const float b = float(int32_t(uint32_t(q[n + k]) << 20 | (hi >> 4) << 28) >> 20);
  const float abs_a = std::fabs(a), abs_b = std::fabs(b);
  const float c = (float(kAxisScale) - abs_a) - abs_b;
  rows[0][0] = a, rows[0][1] = b, rows[0][2] = c;
  if (abs_a <= abs_b) rows[1][0] = 0.0f, rows[1][1] = c, rows[1][2] = -b;
  else rows[1][0] = -c, rows[1][1] = 0.0f, rows[1][2] = a;
  obb_third_row(rows[0], rows[1], rows[2]);
}
/// A stored bound in axis-coded row r's integer units: bound · kAxisBoundToRow[r]
/// (powers of two, exact; the grid's points lie within 440 of its origin, so
/// every bound fits 16 bits, to 1/18 of a grid unit along z, 1/7 along x and
/// 1/4 along y at worst).
inline constexpr float kAxisBoundToRow[3] = {64.0f, 128.0f, 262144.0f};
/// Segment k's integer rows and bound scales of an oriented layout.
template <LeafLayout Leaf>
inline void integer_rows(const uint8_t* q, unsigned n, unsigned k, float (&rows)[3][3]) {
  static_assert(oriented_leaf(Leaf));
  if constexpr (Leaf == LeafLayout::axis_obbs) axis_obb_integer_rows(q, n, k, rows);
  else obb_integer_rows(q, n, k, rows);
}
template <LeafLayout Leaf>
inline constexpr const float (&kBoundToRow)[3] = Leaf == LeafLayout::axis_obbs ? kAxisBoundToRow : kObbBoundToRow;
/// Segment k's rotation as the tests use it (the encoder takes its bounds along these rows).
inline void decode_obb_rotation(const uint8_t* q, unsigned n, unsigned k, float (&rot)[3][3]) {
  obb_integer_rows(q, n, k, rot);
  for (int r = 0; r < 3; ++r)
    for (int a = 0; a < 3; ++a) rot[r][a] *= kObbRowScale[r];
}
inline float obb_raw_bound(const uint8_t* q16, unsigned i) {
  int16_t v;
  std::memcpy(&v, q16 + 2 * i, sizeof v);
  return float(v);
}
/// A row's dot product with a vector, in the order of the SIMD test's fused
/// operations (std::fma rounds once, as vfmadd does).
inline float row_dot(const float (&m)[3], const float (&v)[3]) {
  return std::fma(m[2], v[2], std::fma(m[1], v[1], m[0] * v[0]));
}
}  // namespace detail

/// As leaf_box_mask_scalar, for oriented boxes (of layout Leaf): `q` points
/// at the leaf's leaf_code_bytes(Leaf)·n codes.
template <LeafLayout Leaf = LeafLayout::obbs>
inline unsigned leaf_obb_mask_scalar(const uint8_t* q, unsigned n, const LeafRay& l, float tnear, float tfar,
                                     float* entry = nullptr) {
  const uint8_t* q16 = q + obb_rotation_bytes(Leaf) * n;
  unsigned mask = 0;
  for (unsigned k = 0; k < n; ++k) {
    float rows[3][3];
    detail::integer_rows<Leaf>(q, n, k, rows);
    float t0[3], t1[3];
    for (int row = 0; row < 3; ++row) {
      const float o = detail::row_dot(rows[row], l.o);
      const float id = 1.0f / detail::row_dot(rows[row], l.d);
      const float kappa = detail::kBoundToRow<Leaf>[row];
      t0[row] = std::fma(detail::obb_raw_bound(q16, row * n + k), kappa, -o) * id;
      t1[row] = std::fma(detail::obb_raw_bound(q16, (3 + row) * n + k), kappa, -o) * id;
    }
    float e;
    if (detail::slab(t0[0], t1[0], t0[1], t1[1], t0[2], t1[2], tnear, tfar, e)) mask |= 1u << k;
    if (entry) entry[k] = e;
  }
  return mask;
}

#if defined(__AVX2__)
/// leaf_obb_mask_scalar eight segments per step, the same operations per lane.
/// leaf_boxes16.cpp repeats them in 16 lanes: change both (a test compares them).
template <LeafLayout Leaf = LeafLayout::obbs>
[[gnu::always_inline]] inline unsigned leaf_obb_mask(const uint8_t* q, unsigned n, const LeafRay& l, float tnear,
                                                     float tfar, float* entry = nullptr) {
  const uint8_t* q16 = q + obb_rotation_bytes(Leaf) * n;
  unsigned mask = 0;
  for (unsigned k0 = 0; k0 < n; k0 += 8) {
    auto code_bytes = [&](int j) {
      return _mm_loadl_epi64(reinterpret_cast<const __m128i*>(q + j * n + k0));
    };
    auto bound = [&](unsigned c) {
      const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(q16 + 2 * (c * n + k0)));
      return _mm256_cvtepi32_ps(_mm256_cvtepi16_epi32(b));
    };
    __m256 rot[3][3];
    if constexpr (Leaf == LeafLayout::axis_obbs) {
      // detail::axis_obb_integer_rows, lane by lane.
      const __m256i hi = _mm256_cvtepu8_epi32(code_bytes(2));
      auto coordinate = [&](int j, __m256i nibble) {
        const __m256i low = _mm256_slli_epi32(_mm256_cvtepu8_epi32(code_bytes(j)), 20);
        return _mm256_cvtepi32_ps(_mm256_srai_epi32(_mm256_or_si256(low, _mm256_slli_epi32(nibble, 28)), 20));
      };
      const __m256 a = coordinate(0, hi), b = coordinate(1, _mm256_srli_epi32(hi, 4));
      const __m256 sign = _mm256_set1_ps(-0.0f);
      const __m256 abs_a = _mm256_andnot_ps(sign, a), abs_b = _mm256_andnot_ps(sign, b);
      const __m256 c = _mm256_sub_ps(_mm256_sub_ps(_mm256_set1_ps(float(kAxisScale)), abs_a), abs_b);
      const __m256 y_axis = _mm256_cmp_ps(abs_a, abs_b, _CMP_LE_OQ);  // x = (0, c, −b), else (−c, 0, a)
      rot[0][0] = a, rot[0][1] = b, rot[0][2] = c;
      rot[1][0] = _mm256_andnot_ps(y_axis, _mm256_xor_ps(c, sign));
      rot[1][1] = _mm256_and_ps(y_axis, c);
      rot[1][2] = _mm256_blendv_ps(a, _mm256_xor_ps(b, sign), y_axis);
    } else {
      for (unsigned j = 0; j < kObbRotationBytes; ++j)
        rot[j / 3][j % 3] = _mm256_cvtepi32_ps(_mm256_cvtepi8_epi32(code_bytes(int(j))));
    }
    detail::obb_third_row(rot[0], rot[1], rot[2]);
    __m256 t0[3], t1[3];
    for (int row = 0; row < 3; ++row) {
      // detail::row_dot, lane by lane.
      auto row_dot = [&](const float (&v)[3]) {
        return _mm256_fmadd_ps(rot[row][2], _mm256_set1_ps(v[2]),
                               _mm256_fmadd_ps(rot[row][1], _mm256_set1_ps(v[1]),
                                               _mm256_mul_ps(rot[row][0], _mm256_set1_ps(v[0]))));
      };
      const __m256 o = row_dot(l.o), dd = row_dot(l.d);
      const __m256 id = _mm256_div_ps(_mm256_set1_ps(1.0f), dd);
      const __m256 kappa = _mm256_set1_ps(detail::kBoundToRow<Leaf>[row]);
      t0[row] = _mm256_mul_ps(_mm256_fmsub_ps(bound(unsigned(row)), kappa, o), id);
      t1[row] = _mm256_mul_ps(_mm256_fmsub_ps(bound(unsigned(3 + row)), kappa, o), id);
    }
    mask |= detail::slab8(t0[0], t1[0], t0[1], t1[1], t0[2], t1[2], tnear, tfar, entry ? entry + k0 : nullptr) << k0;
  }
  return mask & ((1u << n) - 1u);
}

/// leaf_box_mask_scalar eight segments per step, the same operations per lane.
/// Reads up to 7 bytes past the leaf's codes (kLeafCodePadding).
[[gnu::always_inline]] inline unsigned leaf_box_mask(const uint8_t* q, unsigned n, const LeafRay& l, float tnear,
                                                     float tfar, float* entry = nullptr) {
  unsigned mask = 0;
  for (unsigned k0 = 0; k0 < n; k0 += 8) {
    auto t = [&](int c, int a) {
      const __m128i codes = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(q + c * n + k0));
      const __m256 v = _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(codes));
      return _mm256_mul_ps(_mm256_sub_ps(v, _mm256_set1_ps(l.o[a])), _mm256_set1_ps(l.d[a]));
    };
    mask |= detail::slab8(t(0, 0), t(3, 0), t(1, 1), t(4, 1), t(2, 2), t(5, 2), tnear, tfar, entry ? entry + k0 : nullptr)
            << k0;
  }
  return mask & ((1u << n) - 1u);
}
#else
inline unsigned leaf_box_mask(const uint8_t* q, unsigned n, const LeafRay& l, float tnear, float tfar,
                              float* entry = nullptr) {
  return leaf_box_mask_scalar(q, n, l, tnear, tfar, entry);
}
template <LeafLayout Leaf = LeafLayout::obbs>
inline unsigned leaf_obb_mask(const uint8_t* q, unsigned n, const LeafRay& l, float tnear, float tfar,
                              float* entry = nullptr) {
  return leaf_obb_mask_scalar<Leaf>(q, n, l, tnear, tfar, entry);
}
#endif

/// The segments of a leaf whose box the ray enters, for either kind of box.
template <LeafLayout Leaf, bool Simd>
[[gnu::always_inline]] inline unsigned leaf_mask(const uint8_t* q, unsigned n, const LeafRay& l, float tnear,
                                                 float tfar, float* entry = nullptr) {
  static_assert(Leaf != LeafLayout::refs);
  if constexpr (Leaf == LeafLayout::boxes)
    return Simd ? leaf_box_mask(q, n, l, tnear, tfar, entry) : leaf_box_mask_scalar(q, n, l, tnear, tfar, entry);
  else
    return Simd ? leaf_obb_mask<Leaf>(q, n, l, tnear, tfar, entry)
                : leaf_obb_mask_scalar<Leaf>(q, n, l, tnear, tfar, entry);
}

}  // namespace hb

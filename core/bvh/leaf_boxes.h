// Boxed leaves, our extension beside the paper's layouts: every segment of a
// leaf gets an 8-bit box in the leaf's frame, the box its parent node tests
// for the leaf (axis aligned under AABB and quantized nodes, oriented under
// OBB nodes). A leaf visit tests all its segments' boxes at once and loads
// only the curves whose box the ray enters. Embree's curve leaves do the same
// with a per-curve oriented box quantized relative to the leaf (curveNi.h).
// 6 bytes per segment, beside its 8-byte reference.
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
#include <cstdint>
#include <span>

#include "core/bvh/build_tree.h"
#include "core/bvh/node_tests.h"

namespace hb {

inline constexpr float kLeafGridScale = 251.0f;
inline constexpr float kLeafGridOffset = 2.0f;

/// 1 / extent of a box along each axis, extents widened so the map onto the
/// unit box stays invertible. OBB nodes' matrices (obb_to_unit_box) and the
/// frames of boxed leaves use this same map.
inline Vec3f unit_scale(const Box3f& b) {
  const Vec3f lo = b.lower, ext = b.extent();
  const float floor = max_component(max(max(lo, -lo), max(b.upper, -b.upper))) * 0x1p-20f + 0x1p-100f;
  return {1.0f / std::max(ext.x, floor), 1.0f / std::max(ext.y, floor), 1.0f / std::max(ext.z, floor)};
}

/// The grid coordinate of unit coordinate u, and the inverse grid direction of
/// an inverse unit direction.
inline float grid_coord(float u) { return u * kLeafGridScale + kLeafGridOffset; }
inline float grid_inv_dir(float inv_unit_dir) { return inv_unit_dir * (1.0f / kLeafGridScale); }

/// The leaf ray of an axis-aligned frame: the world box `b` the parent tests.
inline LeafRay leaf_ray(const RayPrecomp& r, const Box3f& b) {
  const Vec3f s = unit_scale(b);
  LeafRay l;
  for (int a = 0; a < 3; ++a) {
    l.o[a] = grid_coord((r.ray.org[a] - b.lower[a]) * s[a]);
    l.rd[a] = grid_inv_dir(r.inv_dir[a] / s[a]);
  }
  return l;
}

/// The leaf rays of an OBB node's four children in place of the rays in
/// their unit boxes (lane by lane as grid_coord and grid_inv_dir); lane i
/// then reads as UnitRays4::leaf_ray(i).
template <bool Simd>
[[gnu::always_inline]] inline void to_leaf_rays(UnitRays4& u) {
#if defined(__SSE2__)
  if constexpr (Simd) {
    for (int a = 0; a < 3; ++a) {
      const __m128 o = _mm_load_ps(u.o[a]), id = _mm_load_ps(u.inv_dir[a]);
      _mm_store_ps(u.o[a], _mm_add_ps(_mm_mul_ps(o, _mm_set1_ps(kLeafGridScale)), _mm_set1_ps(kLeafGridOffset)));
      _mm_store_ps(u.inv_dir[a], _mm_mul_ps(id, _mm_set1_ps(1.0f / kLeafGridScale)));
    }
    return;
  }
#endif
  for (int a = 0; a < 3; ++a)
    for (int i = 0; i < 4; ++i) u.o[a][i] = grid_coord(u.o[a][i]), u.inv_dir[a][i] = grid_inv_dir(u.inv_dir[a][i]);
}

/// Codes of segments refs[0 … n) in the frame `f` (an OBB; an AABB is one
/// with the identity frame), written structure of arrays: out[c·n + k] is
/// coordinate c (lower x, y, z, then upper x, y, z) of segment k.
void encode_leaf_boxes(const std::vector<Curve>& curves, std::span<const SegmentRef> refs, const OrientedBox& f,
                       uint8_t* out);

/// Bit k set when the ray enters segment k's box closer than tfar: the
/// reference. `q` points at the leaf's 6·n codes.
inline unsigned leaf_box_mask_scalar(const uint8_t* q, unsigned n, const LeafRay& l, float tnear, float tfar) {
  unsigned mask = 0;
  for (unsigned k = 0; k < n; ++k) {
    auto t = [&](int c, int a) { return (float(q[c * n + k]) - l.o[a]) * l.rd[a]; };
    float entry;
    if (detail::slab(t(0, 0), t(3, 0), t(1, 1), t(4, 1), t(2, 2), t(5, 2), tnear, tfar, entry)) mask |= 1u << k;
  }
  return mask;
}

#if defined(__AVX2__)
/// leaf_box_mask_scalar eight segments per step, the same operations per lane.
/// Reads up to 7 bytes past the leaf's codes (Bvh::leaf_boxes is padded).
[[gnu::always_inline]] inline unsigned leaf_box_mask(const uint8_t* q, unsigned n, const LeafRay& l, float tnear,
                                                     float tfar) {
  auto smin = [](__m256 a, __m256 b) { return _mm256_min_ps(b, a); };
  auto smax = [](__m256 a, __m256 b) { return _mm256_max_ps(b, a); };
  unsigned mask = 0;
  for (unsigned k0 = 0; k0 < n; k0 += 8) {
    auto t = [&](int c, int a) {
      const __m128i codes = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(q + c * n + k0));
      const __m256 v = _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(codes));
      return _mm256_mul_ps(_mm256_sub_ps(v, _mm256_set1_ps(l.o[a])), _mm256_set1_ps(l.rd[a]));
    };
    const __m256 t0x = t(0, 0), t1x = t(3, 0), t0y = t(1, 1), t1y = t(4, 1), t0z = t(2, 2), t1z = t(5, 2);
    const __m256 lo = smax(smax(_mm256_set1_ps(tnear), smin(t0x, t1x)), smax(smin(t0y, t1y), smin(t0z, t1z)));
    const __m256 hi = smin(smin(_mm256_set1_ps(tfar), smax(t0x, t1x)), smin(smax(t0y, t1y), smax(t0z, t1z)));
    const __m256 ok = _mm256_or_ps(_mm256_cmp_ps(lo, _mm256_mul_ps(hi, _mm256_set1_ps(detail::kSlabSlack)), _CMP_LE_OQ),
                                   _mm256_cmp_ps(lo, hi, _CMP_LE_OQ));
    mask |= unsigned(_mm256_movemask_ps(ok)) << k0;
  }
  return mask & ((1u << n) - 1u);
}
#else
inline unsigned leaf_box_mask(const uint8_t* q, unsigned n, const LeafRay& l, float tnear, float tfar) {
  return leaf_box_mask_scalar(q, n, l, tnear, tfar);
}
#endif

}  // namespace hb

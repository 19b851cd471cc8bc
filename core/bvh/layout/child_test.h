// What the child tests of every node layout share (one header per layout
// beside this one): what a test returns, the slab test in its scalar form and
// over W lanes, and which slots hold children. A layout's SIMD test performs
// the scalar reference's operations per lane in the same order (Vf's min and
// max keep std::min's and std::max's operand order), so both accept the same
// children with the same entry distances, bit for bit.
#pragma once

#include <algorithm>
#include <cstdint>

#include "core/bvh/node_ref.h"
#include "core/math/simd.h"
#include "core/math/vec.h"
#include "core/ray/ray.h"

namespace hb {

/// Which children the ray enters (bit i), and where.
template <int W>
struct ChildHits {
  int mask = 0;
  alignas(4 * W) float entry[W];
};

/// A quantized node's child boxes as its test decodes them, by coordinate
/// (lower x, y, z, upper x, y, z: Box3f's order) and lane; lanes of live
/// children only.
template <int W>
struct DecodedBoxes {
  alignas(4 * W) float b[6][W];
  Box3f box(int i) const { return {{b[0][i], b[1][i], b[2][i]}, {b[3][i], b[4][i], b[5][i]}}; }
};

/// A ray in a boxed leaf's grid coordinates (leaf_boxes.h), with the ray's
/// own t (the frame maps are affine): origin o and, per axis, what the leaf's
/// test takes: for axis-aligned boxes the inverse direction (slabs,
/// (g − o[a])·d[a]), for oriented boxes the direction itself (dotted with
/// their rows), so that neither divides again.
struct LeafRay {
  float o[3];
  float d[3];
};

/// The ray in each of an OBB node's W child unit boxes: origin o' = M·o + T,
/// direction M·d and its inverse, lane i for child i. Boxed leaves
/// (leaf_boxes.h) take it, in their grid, as their frame.
template <int W>
struct UnitRays {
  alignas(4 * W) float o[3][W];
  alignas(4 * W) float dir[3][W];
  alignas(4 * W) float inv_dir[3][W];
};
using UnitRays4 = UnitRays<4>;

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

#if defined(__AVX2__)
/// Bit i set when child i is not empty: the references' type fields compared
/// four at once (the SIMD node tests' mask; the scalar tests ask is_empty per
/// child).
template <int W>
[[gnu::always_inline]] inline int live_children(const NodeRef (&child)[W]) {
  static_assert(sizeof(NodeRef) == 8 && W % 4 == 0);
  int mask = 0;
  for (int k = 0; k < W; k += 4) {
    const __m256i refs = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(&child[k]));
    const __m256i type = _mm256_and_si256(refs, _mm256_set1_epi64x(7));
    const __m256i empty = _mm256_cmpeq_epi64(type, _mm256_set1_epi64x(int64_t(NodeType::empty)));
    mask |= (~_mm256_movemask_pd(_mm256_castsi256_pd(empty)) & 15) << k;
  }
  return mask;
}

/// detail::slab in W lanes; returns the lanes that pass, and their entry
/// distances where `entry` is given.
template <int W>
[[gnu::always_inline]] inline int slab(Vf<W> t0x, Vf<W> t1x, Vf<W> t0y, Vf<W> t1y, Vf<W> t0z, Vf<W> t1z, float tnear,
                                       float tfar, float* entry = nullptr) {
  using V = Vf<W>;
  const V lo = max(max(V::broadcast(tnear), min(t0x, t1x)), max(min(t0y, t1y), min(t0z, t1z)));
  const V hi = min(min(V::broadcast(tfar), max(t0x, t1x)), min(max(t0y, t1y), max(t0z, t1z)));
  if (entry) lo.store_unaligned(entry);
  return movemask((lo <= hi * V::broadcast(kSlabSlack)) | (lo <= hi));
}

/// Slab distances of W boxes given their bounds per axis, as slab_box.
template <int W>
[[gnu::always_inline]] inline int slab_boxes(const RayPrecomp& r, Vf<W> lx, Vf<W> ux, Vf<W> ly, Vf<W> uy, Vf<W> lz,
                                             Vf<W> uz, float tfar, float* entry) {
  using V = Vf<W>;
  const V ox = V::broadcast(r.ray.org.x), oy = V::broadcast(r.ray.org.y), oz = V::broadcast(r.ray.org.z);
  const V ix = V::broadcast(r.inv_dir.x), iy = V::broadcast(r.inv_dir.y), iz = V::broadcast(r.inv_dir.z);
  return slab<W>((lx - ox) * ix, (ux - ox) * ix, (ly - oy) * iy, (uy - oy) * iy, (lz - oz) * iz, (uz - oz) * iz,
                 r.ray.tnear, tfar, entry);
}

/// detail::slab in eight lanes for kernels that keep raw registers (boxed
/// leaves): the lanes that pass, and their entry distances where `entry` is given.
[[gnu::always_inline]] inline unsigned slab8(__m256 t0x, __m256 t1x, __m256 t0y, __m256 t1y, __m256 t0z, __m256 t1z,
                                             float tnear, float tfar, float* entry = nullptr) {
  return unsigned(slab<8>({t0x}, {t1x}, {t0y}, {t1y}, {t0z}, {t1z}, tnear, tfar, entry));
}
#endif

}  // namespace detail

}  // namespace hb

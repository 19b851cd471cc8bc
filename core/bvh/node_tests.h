// A ray against the W children of a node, for each layout: the scalar
// reference and a W-wide SIMD version (SSE for 4, AVX for 8) that performs
// the same operations per lane in the same order (std::min(a, b) is
// _mm_min_ps(b, a), likewise max), so both accept the same children with the
// same entry distances, bit for bit.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/bvh/nodes.h"
#include "core/ray/ray.h"

#if defined(__AVX2__)
#include <immintrin.h>
#if !defined(__FMA__)
#error "the AVX2 kernels use fused multiply-adds: build with -march=x86-64-v3 (HAIRBENCH_ISA) or add -mfma"
#endif
#endif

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
/// Bit i set when child i is not empty: the four references' type fields
/// compared at once (the SIMD node tests' mask; the scalar tests ask
/// is_empty per child).
[[gnu::always_inline]] inline int live_children(const NodeRef (&child)[4]) {
  static_assert(sizeof(NodeRef) == 8);
  const __m256i refs = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(child));
  const __m256i type = _mm256_and_si256(refs, _mm256_set1_epi64x(7));
  const __m256i empty = _mm256_cmpeq_epi64(type, _mm256_set1_epi64x(int64_t(NodeType::empty)));
  return ~_mm256_movemask_pd(_mm256_castsi256_pd(empty)) & 15;
}

// std::min(a, b) = b < a ? b : a = _mm_min_ps(b, a); std::max(a, b) = _mm_max_ps(b, a).
inline __m128 smin(__m128 a, __m128 b) { return _mm_min_ps(b, a); }
inline __m128 smax(__m128 a, __m128 b) { return _mm_max_ps(b, a); }

/// detail::slab in four lanes; returns the lanes that pass.
[[gnu::always_inline]] inline int slab4(__m128 t0x, __m128 t1x, __m128 t0y, __m128 t1y, __m128 t0z, __m128 t1z,
                                        float tnear, float tfar, float* entry) {
  __m128 lo = smax(smax(_mm_set1_ps(tnear), smin(t0x, t1x)), smax(smin(t0y, t1y), smin(t0z, t1z)));
  __m128 hi = smin(smin(_mm_set1_ps(tfar), smax(t0x, t1x)), smin(smax(t0y, t1y), smax(t0z, t1z)));
  _mm_storeu_ps(entry, lo);
  __m128 ok = _mm_or_ps(_mm_cmple_ps(lo, _mm_mul_ps(hi, _mm_set1_ps(kSlabSlack))), _mm_cmple_ps(lo, hi));
  return _mm_movemask_ps(ok);
}

/// Slab distances of four boxes given their bounds per axis.
[[gnu::always_inline]] inline int slab_boxes4(const RayPrecomp& r, __m128 lx, __m128 ux, __m128 ly, __m128 uy,
                                              __m128 lz, __m128 uz, float tfar, float* entry) {
  const __m128 ox = _mm_set1_ps(r.ray.org.x), oy = _mm_set1_ps(r.ray.org.y), oz = _mm_set1_ps(r.ray.org.z);
  const __m128 ix = _mm_set1_ps(r.inv_dir.x), iy = _mm_set1_ps(r.inv_dir.y), iz = _mm_set1_ps(r.inv_dir.z);
  return slab4(_mm_mul_ps(_mm_sub_ps(lx, ox), ix), _mm_mul_ps(_mm_sub_ps(ux, ox), ix),
               _mm_mul_ps(_mm_sub_ps(ly, oy), iy), _mm_mul_ps(_mm_sub_ps(uy, oy), iy),
               _mm_mul_ps(_mm_sub_ps(lz, oz), iz), _mm_mul_ps(_mm_sub_ps(uz, oz), iz), r.ray.tnear, tfar, entry);
}

// ---- eight lanes (8-wide nodes, and the boxes of boxed leaves) -------------

[[gnu::always_inline]] inline int live_children(const NodeRef (&child)[8]) {
  const NodeRef(&lo)[4] = *reinterpret_cast<const NodeRef(*)[4]>(&child[0]);
  const NodeRef(&hi)[4] = *reinterpret_cast<const NodeRef(*)[4]>(&child[4]);
  return live_children(lo) | (live_children(hi) << 4);
}

inline __m256 smin(__m256 a, __m256 b) { return _mm256_min_ps(b, a); }
inline __m256 smax(__m256 a, __m256 b) { return _mm256_max_ps(b, a); }

/// detail::slab in eight lanes; returns the lanes that pass, and their entry
/// distances where `entry` is given.
[[gnu::always_inline]] inline unsigned slab8(__m256 t0x, __m256 t1x, __m256 t0y, __m256 t1y, __m256 t0z,
                                             __m256 t1z, float tnear, float tfar, float* entry = nullptr) {
  const __m256 lo = smax(smax(_mm256_set1_ps(tnear), smin(t0x, t1x)), smax(smin(t0y, t1y), smin(t0z, t1z)));
  const __m256 hi = smin(smin(_mm256_set1_ps(tfar), smax(t0x, t1x)), smin(smax(t0y, t1y), smax(t0z, t1z)));
  if (entry) _mm256_storeu_ps(entry, lo);
  const __m256 ok = _mm256_or_ps(_mm256_cmp_ps(lo, _mm256_mul_ps(hi, _mm256_set1_ps(kSlabSlack)), _CMP_LE_OQ),
                                 _mm256_cmp_ps(lo, hi, _CMP_LE_OQ));
  return unsigned(_mm256_movemask_ps(ok));
}

/// Slab distances of eight boxes given their bounds per axis.
[[gnu::always_inline]] inline int slab_boxes8(const RayPrecomp& r, __m256 lx, __m256 ux, __m256 ly, __m256 uy,
                                              __m256 lz, __m256 uz, float tfar, float* entry) {
  const __m256 ox = _mm256_set1_ps(r.ray.org.x), oy = _mm256_set1_ps(r.ray.org.y), oz = _mm256_set1_ps(r.ray.org.z);
  const __m256 ix = _mm256_set1_ps(r.inv_dir.x), iy = _mm256_set1_ps(r.inv_dir.y), iz = _mm256_set1_ps(r.inv_dir.z);
  return int(slab8(_mm256_mul_ps(_mm256_sub_ps(lx, ox), ix), _mm256_mul_ps(_mm256_sub_ps(ux, ox), ix),
                   _mm256_mul_ps(_mm256_sub_ps(ly, oy), iy), _mm256_mul_ps(_mm256_sub_ps(uy, oy), iy),
                   _mm256_mul_ps(_mm256_sub_ps(lz, oz), iz), _mm256_mul_ps(_mm256_sub_ps(uz, oz), iz), r.ray.tnear,
                   tfar, entry));
}
#endif

}  // namespace detail

// ---- AABB nodes ------------------------------------------------------------

template <int W>
ChildHits<W> intersect_children_scalar(const AABBNode<W>& n, const RayPrecomp& r, float tfar) {
  ChildHits<W> h;
  for (int i = 0; i < W; ++i)
    if (!n.child[i].is_empty() && detail::slab_box(r, n.box(i), tfar, h.entry[i])) h.mask |= 1 << i;
  return h;
}

// ---- Quantized nodes: child boxes decoded from the parent's box (the frame) --

template <int W>
ChildHits<W> intersect_children_scalar(const QuantNode<W>& n, const Box3f& frame, const RayPrecomp& r, float tfar,
                                       DecodedBoxes<W>& boxes) {
  ChildHits<W> h;
  for (int i = 0; i < W; ++i) {
    if (n.child[i].is_empty()) continue;
    const Box3f b = decode_child_box(n, i, frame);
    for (int a = 0; a < 3; ++a) boxes.b[a][i] = b.lower[a], boxes.b[3 + a][i] = b.upper[a];
    if (detail::slab_box(r, b, tfar, h.entry[i])) h.mask |= 1 << i;
  }
  return h;
}

/// A framed quantized node (its frame is its own); `boxes` as above.
template <int W>
ChildHits<W> intersect_children_scalar(const FramedQuantNode<W>& n, const RayPrecomp& r, float tfar,
                                       DecodedBoxes<W>& boxes) {
  ChildHits<W> h;
  for (int i = 0; i < W; ++i) {
    if (n.q.child[i].is_empty()) continue;
    const Box3f b = decode_child_box(n, i);
    for (int a = 0; a < 3; ++a) boxes.b[a][i] = b.lower[a], boxes.b[3 + a][i] = b.upper[a];
    if (detail::slab_box(r, b, tfar, h.entry[i])) h.mask |= 1 << i;
  }
  return h;
}

// ---- OBB nodes: the ray taken into each child's unit-box space ---------------

/// `unit`, when given, receives the ray in every live child's unit box.
template <int W>
ChildHits<W> intersect_children_scalar(const OBBNode<W>& n, const RayPrecomp& r, float tfar,
                                       UnitRays<W>* unit = nullptr) {
  ChildHits<W> h;
  const Vec3f o = r.ray.org, d = r.ray.dir;
  for (int i = 0; i < W; ++i) {
    if (n.child[i].is_empty()) continue;
    // o' = M·o + T, d' = M·d, in the SIMD tests' fused operations (std::fma
    // rounds once, as vfmadd does).
    float oo[3], idd[3];
    for (int k = 0; k < 3; ++k) {
      oo[k] = std::fma(n.m[k][2][i], o.z, std::fma(n.m[k][1][i], o.y, std::fma(n.m[k][0][i], o.x, n.m[k][3][i])));
      const float dd = std::fma(n.m[k][2][i], d.z, std::fma(n.m[k][1][i], d.y, n.m[k][0][i] * d.x));
      idd[k] = 1.0f / dd;
      if (unit) unit->o[k][i] = oo[k], unit->dir[k][i] = dd, unit->inv_dir[k][i] = idd[k];
    }
    if (detail::slab(-oo[0] * idd[0], (1.0f - oo[0]) * idd[0], -oo[1] * idd[1], (1.0f - oo[1]) * idd[1],
                     -oo[2] * idd[2], (1.0f - oo[2]) * idd[2], r.ray.tnear, tfar, h.entry[i]))
      h.mask |= 1 << i;
  }
  return h;
}

#if defined(__AVX2__)
inline constexpr bool kSimdNodes = true;

[[gnu::always_inline]] inline ChildHits<4> intersect_children_simd(const AABBNode4& n, const RayPrecomp& r, float tfar) {
  ChildHits<4> h;
  h.mask = detail::slab_boxes4(r, _mm_load_ps(n.lower_x), _mm_load_ps(n.upper_x), _mm_load_ps(n.lower_y),
                               _mm_load_ps(n.upper_y), _mm_load_ps(n.lower_z), _mm_load_ps(n.upper_z), tfar,
                               h.entry) &
           detail::live_children(n.child);
  return h;
}

[[gnu::always_inline]] inline ChildHits<8> intersect_children_simd(const AABBNode<8>& n, const RayPrecomp& r,
                                                                   float tfar) {
  ChildHits<8> h;
  h.mask = detail::slab_boxes8(r, _mm256_load_ps(n.lower_x), _mm256_load_ps(n.upper_x), _mm256_load_ps(n.lower_y),
                               _mm256_load_ps(n.upper_y), _mm256_load_ps(n.lower_z), _mm256_load_ps(n.upper_z), tfar,
                               h.entry) &
           detail::live_children(n.child);
  return h;
}

[[gnu::always_inline]] inline ChildHits<4> intersect_children_simd(const QuantNode4& n, const Box3f& frame,
                                                                   const RayPrecomp& r, float tfar,
                                                                   DecodedBoxes<4>& boxes) {
  // decode_lower(lo, step, q) = fma(q, step, lo); decode_upper = fma(−(255 − q), step, hi).
  auto q4 = [](const uint8_t* q) {
    return _mm_cvtepi32_ps(_mm_cvtepu8_epi32(_mm_cvtsi32_si128(*reinterpret_cast<const int*>(q))));
  };
  auto nq4 = [](const uint8_t* q) {
    __m128i v = _mm_cvtepu8_epi32(_mm_cvtsi32_si128(*reinterpret_cast<const int*>(q)));
    return _mm_cvtepi32_ps(_mm_sub_epi32(_mm_set1_epi32(255), v));
  };
  auto axis = [&](float lo, float hi, const uint8_t* ql, const uint8_t* qu, __m128& l, __m128& u) {
    __m128 step = _mm_set1_ps(quant_step(lo, hi));
    l = _mm_fmadd_ps(q4(ql), step, _mm_set1_ps(lo));
    u = _mm_fnmadd_ps(nq4(qu), step, _mm_set1_ps(hi));
  };
  __m128 lx, ux, ly, uy, lz, uz;
  axis(frame.lower.x, frame.upper.x, n.lower_x, n.upper_x, lx, ux);
  axis(frame.lower.y, frame.upper.y, n.lower_y, n.upper_y, ly, uy);
  axis(frame.lower.z, frame.upper.z, n.lower_z, n.upper_z, lz, uz);
  ChildHits<4> h;
  h.mask = detail::slab_boxes4(r, lx, ux, ly, uy, lz, uz, tfar, h.entry) & detail::live_children(n.child);
  _mm_store_ps(boxes.b[0], lx), _mm_store_ps(boxes.b[1], ly), _mm_store_ps(boxes.b[2], lz);
  _mm_store_ps(boxes.b[3], ux), _mm_store_ps(boxes.b[4], uy), _mm_store_ps(boxes.b[5], uz);
  return h;
}

[[gnu::always_inline]] inline ChildHits<8> intersect_children_simd(const QuantNode<8>& n, const Box3f& frame,
                                                                   const RayPrecomp& r, float tfar,
                                                                   DecodedBoxes<8>& boxes) {
  // As the 4-wide test, eight codes per load.
  auto codes = [](const uint8_t* q) {
    return _mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(q)));
  };
  auto axis = [&](float lo, float hi, const uint8_t* ql, const uint8_t* qu, __m256& l, __m256& u) {
    const __m256 step = _mm256_set1_ps(quant_step(lo, hi));
    l = _mm256_fmadd_ps(_mm256_cvtepi32_ps(codes(ql)), step, _mm256_set1_ps(lo));
    const __m256 nq = _mm256_cvtepi32_ps(_mm256_sub_epi32(_mm256_set1_epi32(255), codes(qu)));
    u = _mm256_fnmadd_ps(nq, step, _mm256_set1_ps(hi));
  };
  __m256 lx, ux, ly, uy, lz, uz;
  axis(frame.lower.x, frame.upper.x, n.lower_x, n.upper_x, lx, ux);
  axis(frame.lower.y, frame.upper.y, n.lower_y, n.upper_y, ly, uy);
  axis(frame.lower.z, frame.upper.z, n.lower_z, n.upper_z, lz, uz);
  ChildHits<8> h;
  h.mask = detail::slab_boxes8(r, lx, ux, ly, uy, lz, uz, tfar, h.entry) & detail::live_children(n.child);
  _mm256_store_ps(boxes.b[0], lx), _mm256_store_ps(boxes.b[1], ly), _mm256_store_ps(boxes.b[2], lz);
  _mm256_store_ps(boxes.b[3], ux), _mm256_store_ps(boxes.b[4], uy), _mm256_store_ps(boxes.b[5], uz);
  return h;
}

[[gnu::always_inline]] inline ChildHits<4> intersect_children_simd(const FramedQuantNode<4>& n, const RayPrecomp& r,
                                                                   float tfar, DecodedBoxes<4>& boxes) {
  // decode_framed(start, step, q) = fma(q, step, start), lower and upper alike.
  auto decode = [&](const uint8_t* codes, int a) {
    const __m128 v = _mm_cvtepi32_ps(_mm_cvtepu8_epi32(_mm_cvtsi32_si128(*reinterpret_cast<const int*>(codes))));
    return _mm_fmadd_ps(v, _mm_set1_ps(n.step[a]), _mm_set1_ps(n.start[a]));
  };
  const QuantNode<4>& q = n.q;
  const __m128 lx = decode(q.lower_x, 0), ux = decode(q.upper_x, 0), ly = decode(q.lower_y, 1);
  const __m128 uy = decode(q.upper_y, 1), lz = decode(q.lower_z, 2), uz = decode(q.upper_z, 2);
  ChildHits<4> h;
  h.mask = detail::slab_boxes4(r, lx, ux, ly, uy, lz, uz, tfar, h.entry) & detail::live_children(q.child);
  _mm_store_ps(boxes.b[0], lx), _mm_store_ps(boxes.b[1], ly), _mm_store_ps(boxes.b[2], lz);
  _mm_store_ps(boxes.b[3], ux), _mm_store_ps(boxes.b[4], uy), _mm_store_ps(boxes.b[5], uz);
  return h;
}

[[gnu::always_inline]] inline ChildHits<8> intersect_children_simd(const FramedQuantNode<8>& n, const RayPrecomp& r,
                                                                   float tfar, DecodedBoxes<8>& boxes) {
  // As the 4-wide test, eight codes per load.
  auto decode = [&](const uint8_t* codes, int a) {
    const __m256 v =
        _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(codes))));
    return _mm256_fmadd_ps(v, _mm256_set1_ps(n.step[a]), _mm256_set1_ps(n.start[a]));
  };
  const QuantNode<8>& q = n.q;
  const __m256 lx = decode(q.lower_x, 0), ux = decode(q.upper_x, 0), ly = decode(q.lower_y, 1);
  const __m256 uy = decode(q.upper_y, 1), lz = decode(q.lower_z, 2), uz = decode(q.upper_z, 2);
  ChildHits<8> h;
  h.mask = detail::slab_boxes8(r, lx, ux, ly, uy, lz, uz, tfar, h.entry) & detail::live_children(q.child);
  _mm256_store_ps(boxes.b[0], lx), _mm256_store_ps(boxes.b[1], ly), _mm256_store_ps(boxes.b[2], lz);
  _mm256_store_ps(boxes.b[3], ux), _mm256_store_ps(boxes.b[4], uy), _mm256_store_ps(boxes.b[5], uz);
  return h;
}

[[gnu::always_inline]] inline ChildHits<4> intersect_children_simd(const OBBNode4& n, const RayPrecomp& r, float tfar,
                                                                   UnitRays4* unit = nullptr) {
  const __m128 ox = _mm_set1_ps(r.ray.org.x), oy = _mm_set1_ps(r.ray.org.y), oz = _mm_set1_ps(r.ray.org.z);
  const __m128 dx = _mm_set1_ps(r.ray.dir.x), dy = _mm_set1_ps(r.ray.dir.y), dz = _mm_set1_ps(r.ray.dir.z);
  const __m128 one = _mm_set1_ps(1.0f), sign = _mm_set1_ps(-0.0f);
  __m128 t0[3], t1[3];
  for (int k = 0; k < 3; ++k) {
    __m128 m0 = _mm_load_ps(n.m[k][0]), m1 = _mm_load_ps(n.m[k][1]), m2 = _mm_load_ps(n.m[k][2]);
    __m128 oo = _mm_fmadd_ps(m2, oz, _mm_fmadd_ps(m1, oy, _mm_fmadd_ps(m0, ox, _mm_load_ps(n.m[k][3]))));
    __m128 dd = _mm_fmadd_ps(m2, dz, _mm_fmadd_ps(m1, dy, _mm_mul_ps(m0, dx)));
    __m128 idd = _mm_div_ps(one, dd);
    if (unit) _mm_store_ps(unit->o[k], oo), _mm_store_ps(unit->dir[k], dd), _mm_store_ps(unit->inv_dir[k], idd);
    t0[k] = _mm_mul_ps(_mm_xor_ps(oo, sign), idd);
    t1[k] = _mm_mul_ps(_mm_sub_ps(one, oo), idd);
  }
  ChildHits<4> h;
  h.mask = detail::slab4(t0[0], t1[0], t0[1], t1[1], t0[2], t1[2], r.ray.tnear, tfar, h.entry) &
           detail::live_children(n.child);
  return h;
}

[[gnu::always_inline]] inline ChildHits<8> intersect_children_simd(const OBBNode<8>& n, const RayPrecomp& r,
                                                                   float tfar, UnitRays<8>* unit = nullptr) {
  const __m256 ox = _mm256_set1_ps(r.ray.org.x), oy = _mm256_set1_ps(r.ray.org.y), oz = _mm256_set1_ps(r.ray.org.z);
  const __m256 dx = _mm256_set1_ps(r.ray.dir.x), dy = _mm256_set1_ps(r.ray.dir.y), dz = _mm256_set1_ps(r.ray.dir.z);
  const __m256 one = _mm256_set1_ps(1.0f), sign = _mm256_set1_ps(-0.0f);
  __m256 t0[3], t1[3];
  for (int k = 0; k < 3; ++k) {
    const __m256 m0 = _mm256_load_ps(n.m[k][0]), m1 = _mm256_load_ps(n.m[k][1]), m2 = _mm256_load_ps(n.m[k][2]);
    const __m256 oo = _mm256_fmadd_ps(m2, oz, _mm256_fmadd_ps(m1, oy, _mm256_fmadd_ps(m0, ox, _mm256_load_ps(n.m[k][3]))));
    const __m256 dd = _mm256_fmadd_ps(m2, dz, _mm256_fmadd_ps(m1, dy, _mm256_mul_ps(m0, dx)));
    const __m256 idd = _mm256_div_ps(one, dd);
    if (unit)
      _mm256_store_ps(unit->o[k], oo), _mm256_store_ps(unit->dir[k], dd), _mm256_store_ps(unit->inv_dir[k], idd);
    t0[k] = _mm256_mul_ps(_mm256_xor_ps(oo, sign), idd);
    t1[k] = _mm256_mul_ps(_mm256_sub_ps(one, oo), idd);
  }
  ChildHits<8> h;
  h.mask = int(detail::slab8(t0[0], t1[0], t0[1], t1[1], t0[2], t1[2], r.ray.tnear, tfar, h.entry)) &
           detail::live_children(n.child);
  return h;
}
#else
inline constexpr bool kSimdNodes = false;
template <int W>
ChildHits<W> intersect_children_simd(const AABBNode<W>& n, const RayPrecomp& r, float tfar) {
  return intersect_children_scalar(n, r, tfar);
}
template <int W>
ChildHits<W> intersect_children_simd(const QuantNode<W>& n, const Box3f& frame, const RayPrecomp& r, float tfar,
                                     DecodedBoxes<W>& boxes) {
  return intersect_children_scalar(n, frame, r, tfar, boxes);
}
template <int W>
ChildHits<W> intersect_children_simd(const FramedQuantNode<W>& n, const RayPrecomp& r, float tfar,
                                     DecodedBoxes<W>& boxes) {
  return intersect_children_scalar(n, r, tfar, boxes);
}
template <int W>
ChildHits<W> intersect_children_simd(const OBBNode<W>& n, const RayPrecomp& r, float tfar,
                                     UnitRays<W>* unit = nullptr) {
  return intersect_children_scalar(n, r, tfar, unit);
}
#endif

}  // namespace hb

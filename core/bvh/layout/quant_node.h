// The quantized node of Martinek et al. 2018 (Section 3.3), whose children
// are 8-bit boxes in the frame its parent kept, 4-wide with the byte count the
// paper states and 8-wide (our extension); the framed quantized node, which
// keeps its own frame (our extension); their codes; and the child test of
// each: the scalar reference and one SIMD version over the W lanes, which
// also hand over the child boxes they decoded.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/bvh/layout/child_test.h"
#include "core/bvh/memory_bytes.h"
#include "core/bvh/node_ref.h"
#include "core/math/vec.h"

namespace hb {

/// Quantized AABB node (Section 3.3): "56 bytes per quantized AABB (24 bytes
/// for the bounds and 32 bytes for the four child pointers)" (W = 4; 112 B for
/// W = 8). Child boxes are 8-bit grid coordinates in the node's own box, which
/// traversal knows from the parent (it is carried on the stack): no frame is stored.
template <int W>
struct alignas(8) QuantNode {
  uint8_t lower_x[W];
  uint8_t upper_x[W];
  uint8_t lower_y[W];
  uint8_t upper_y[W];
  uint8_t lower_z[W];
  uint8_t upper_z[W];  ///< (6·W B of bounds)
  NodeRef child[W];    ///< 8·W B

  /// The category memory accounting counts these nodes in.
  static constexpr uint64_t MemoryBytes::*kMemoryCategory = &MemoryBytes::quant;
};
using QuantNode4 = QuantNode<4>;
static_assert(sizeof(QuantNode4) == 56, "Padding issue? The paper's quantized node is 56 B");
static_assert(sizeof(QuantNode<8>) == 112);

/// Quantized AABB node with its own frame, our extension (the layout of
/// Embree's quantized BVH8 nodes, bvh_node_qaabb.h): the paper's node plus
/// the origin and step of its grid, 24 B more (80 B for W = 4, 136 B for
/// W = 8). Every coordinate, lower or upper, decodes as start + q·step
/// (decode_framed), so traversal carries no frame for it and its children
/// are coded in the union of their own boxes, not in what the parent kept.
template <int W>
struct alignas(8) FramedQuantNode {
  QuantNode<W> q;  ///< the paper's node: the children's codes and references
  float start[3];  ///< the grid's origin, per axis
  float step[3];   ///< one code's width, per axis: start + 255·step ≥ the node's upper bound

  static constexpr uint64_t MemoryBytes::*kMemoryCategory = &MemoryBytes::quant;
};
static_assert(sizeof(FramedQuantNode<4>) == 80 && sizeof(FramedQuantNode<8>) == 136);

/// Decoding of 8-bit coordinates on the frame [lo, hi] of one axis with 255
/// steps. Lower bounds count up from lo and upper bounds down from hi, so q = 0
/// decodes to exactly lo and q = 255 to exactly hi: a conservative code always
/// exists. Encoder and traversal call these same functions, and the SIMD
/// tests perform their fused multiply-adds (std::fma rounds once, as vfmadd
/// does), so the decoded box is the one the encoder checked.
inline float quant_step(float lo, float hi) { return (hi - lo) * (1.0f / 255.0f); }
inline float decode_lower(float lo, float step, uint8_t q) { return std::fma(float(q), step, lo); }
inline float decode_upper(float hi, float step, uint8_t q) { return std::fma(-float(255 - q), step, hi); }

/// The largest q whose decoded lower bound is ≤ v (v ≥ lo).
inline uint8_t encode_lower(float lo, float step, float v) {
  if (!(step > 0.0f)) return 0;
  int q = std::clamp(int(std::floor((v - lo) / step)), 0, 255);
  while (q > 0 && decode_lower(lo, step, uint8_t(q)) > v) --q;
  while (q < 255 && decode_lower(lo, step, uint8_t(q + 1)) <= v) ++q;
  return uint8_t(q);
}
/// The smallest q whose decoded upper bound is ≥ v (v ≤ hi).
inline uint8_t encode_upper(float hi, float step, float v) {
  if (!(step > 0.0f)) return 255;
  int q = std::clamp(255 - int(std::floor((hi - v) / step)), 0, 255);
  while (q < 255 && decode_upper(hi, step, uint8_t(q)) < v) ++q;
  while (q > 0 && decode_upper(hi, step, uint8_t(q - 1)) >= v) --q;
  return uint8_t(q);
}

/// A framed node's coordinate: start + q·step in one rounding (std::fma, as vfmadd).
inline float decode_framed(float start, float step, uint8_t q) { return std::fma(float(q), step, start); }
/// The smallest q whose decode_framed is ≥ v (v ≤ start + 255·step).
inline uint8_t encode_framed_upper(float start, float step, float v) {
  if (!(step > 0.0f)) return 0;
  int q = std::clamp(int(std::ceil((v - start) / step)), 0, 255);
  while (q < 255 && decode_framed(start, step, uint8_t(q)) < v) ++q;
  while (q > 0 && decode_framed(start, step, uint8_t(q - 1)) >= v) --q;
  return uint8_t(q);
}
/// A framed node's grid over [lo, hi] on one axis: start lo and the smallest
/// step found whose code 255 reaches hi.
inline float framed_step(float lo, float hi) {
  float step = (hi - lo) * (1.0f / 255.0f);
  while (decode_framed(lo, step, 255) < hi && std::isfinite(step)) step = std::nextafter(step, INFINITY);
  return step;
}

/// Child i's box as a framed node codes it.
template <int W>
Box3f decode_child_box(const FramedQuantNode<W>& n, int i) {
  auto d = [&](int a, uint8_t q) { return decode_framed(n.start[a], n.step[a], q); };
  const QuantNode<W>& q = n.q;
  return {{d(0, q.lower_x[i]), d(1, q.lower_y[i]), d(2, q.lower_z[i])},
          {d(0, q.upper_x[i]), d(1, q.upper_y[i]), d(2, q.upper_z[i])}};
}

/// Child i's box decoded in the node's frame `frame` (the node's own box).
template <int W>
Box3f decode_child_box(const QuantNode<W>& n, int i, const Box3f& frame) {
  Vec3f step{quant_step(frame.lower.x, frame.upper.x), quant_step(frame.lower.y, frame.upper.y),
             quant_step(frame.lower.z, frame.upper.z)};
  return {{decode_lower(frame.lower.x, step.x, n.lower_x[i]), decode_lower(frame.lower.y, step.y, n.lower_y[i]),
           decode_lower(frame.lower.z, step.z, n.lower_z[i])},
          {decode_upper(frame.upper.x, step.x, n.upper_x[i]), decode_upper(frame.upper.y, step.y, n.upper_y[i]),
           decode_upper(frame.upper.z, step.z, n.upper_z[i])}};
}

// ---- Child tests ---------------------------------------------------------------

/// The paper's node: child boxes decoded in its frame `frame` (the box its
/// parent kept), into `boxes`.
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

#if defined(__AVX2__)
namespace detail {
/// The slab test of W decoded boxes, which go to `boxes` in their lanes.
template <int W>
[[gnu::always_inline]] inline ChildHits<W> decoded_boxes_hits(const RayPrecomp& r, float tfar, Vf<W> lx, Vf<W> ux,
                                                              Vf<W> ly, Vf<W> uy, Vf<W> lz, Vf<W> uz,
                                                              const NodeRef (&child)[W], DecodedBoxes<W>& boxes) {
  ChildHits<W> h;
  h.mask = slab_boxes<W>(r, lx, ux, ly, uy, lz, uz, tfar, h.entry) & live_children(child);
  lx.store(boxes.b[0]), ly.store(boxes.b[1]), lz.store(boxes.b[2]);
  ux.store(boxes.b[3]), uy.store(boxes.b[4]), uz.store(boxes.b[5]);
  return h;
}
}  // namespace detail
#endif

/// intersect_children_scalar, the W children at once (the scalar test without AVX2).
template <int W>
[[gnu::always_inline]] inline ChildHits<W> intersect_children_simd(const QuantNode<W>& n, const Box3f& frame,
                                                                   const RayPrecomp& r, float tfar,
                                                                   DecodedBoxes<W>& boxes) {
#if defined(__AVX2__)
  using V = Vf<W>;
  // decode_lower(lo, step, q) = fma(q, step, lo); decode_upper = fma(−(255 − q), step, hi).
  auto axis = [&](float lo, float hi, const uint8_t* ql, const uint8_t* qu, V& l, V& u) {
    const V step = V::broadcast(quant_step(lo, hi));
    l = fmadd(V::codes(ql), step, V::broadcast(lo));
    u = fnmadd(V::codes_below_255(qu), step, V::broadcast(hi));
  };
  V lx, ux, ly, uy, lz, uz;
  axis(frame.lower.x, frame.upper.x, n.lower_x, n.upper_x, lx, ux);
  axis(frame.lower.y, frame.upper.y, n.lower_y, n.upper_y, ly, uy);
  axis(frame.lower.z, frame.upper.z, n.lower_z, n.upper_z, lz, uz);
  return detail::decoded_boxes_hits<W>(r, tfar, lx, ux, ly, uy, lz, uz, n.child, boxes);
#else
  return intersect_children_scalar(n, frame, r, tfar, boxes);
#endif
}

/// intersect_children_scalar, the W children at once (the scalar test without AVX2).
template <int W>
[[gnu::always_inline]] inline ChildHits<W> intersect_children_simd(const FramedQuantNode<W>& n, const RayPrecomp& r,
                                                                   float tfar, DecodedBoxes<W>& boxes) {
#if defined(__AVX2__)
  using V = Vf<W>;
  // decode_framed(start, step, q) = fma(q, step, start), lower and upper alike.
  auto decode = [&](const uint8_t* codes, int a) {
    return fmadd(V::codes(codes), V::broadcast(n.step[a]), V::broadcast(n.start[a]));
  };
  const QuantNode<W>& q = n.q;
  const V lx = decode(q.lower_x, 0), ux = decode(q.upper_x, 0), ly = decode(q.lower_y, 1);
  const V uy = decode(q.upper_y, 1), lz = decode(q.lower_z, 2), uz = decode(q.upper_z, 2);
  return detail::decoded_boxes_hits<W>(r, tfar, lx, ux, ly, uy, lz, uz, q.child, boxes);
#else
  return intersect_children_scalar(n, r, tfar, boxes);
#endif
}

}  // namespace hb

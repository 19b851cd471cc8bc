// The three node layouts of Martinek et al. 2018 (Sections 3.2, 3.3), 4-wide
// with the byte counts the paper states, and the same layouts 8-wide (our
// extension, as Embree's BVH8 on AVX2). Fields are structure-of-arrays over
// the W children so a SIMD kernel loads one field for all of them at once.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/bvh/node_ref.h"
#include "core/math/vec.h"

namespace hb {

/// Branching factors a hierarchy may have: the paper's 4 and our 8.
inline constexpr int kMaxWidth = 8;

/// AABB node (Section 3.2): "an AABB consumes 128 bytes (96 bytes for the
/// bounds and 32 bytes for the four child pointers)" (W = 4; 256 B for W = 8).
template <int W>
struct alignas(64) AABBNode {
  float lower_x[W];  ///< box minima, x, one per child
  float upper_x[W];
  float lower_y[W];
  float upper_y[W];
  float lower_z[W];
  float upper_z[W];  ///< (24·W B of bounds)
  NodeRef child[W];  ///< 8·W B

  Box3f box(int i) const { return {{lower_x[i], lower_y[i], lower_z[i]}, {upper_x[i], upper_y[i], upper_z[i]}}; }
  void set_box(int i, const Box3f& b) {
    lower_x[i] = b.lower.x; lower_y[i] = b.lower.y; lower_z[i] = b.lower.z;
    upper_x[i] = b.upper.x; upper_y[i] = b.upper.y; upper_z[i] = b.upper.z;
  }
};
using AABBNode4 = AABBNode<4>;
static_assert(sizeof(AABBNode4) == 128, "Padding issue? The paper's AABB node is 128 B");
static_assert(sizeof(AABBNode<8>) == 256);

/// OBB node (Section 3.2): "an OBB consumes almost twice as much, i.e. 224
/// bytes (192 bytes for the transformation matrices as well as 32 bytes for its
/// children)" (W = 4; 448 B for W = 8). Child i's matrix maps world space
/// affinely onto the unit box [0,1]^3 that bounds the child: p' = M·p + T. The
/// ray parameter t is the same in both spaces, so hits compare without conversion.
template <int W>
struct alignas(32) OBBNode {
  float m[3][4][W];  ///< 48·W B  m[row][col][child]; col 3 is the translation T
  NodeRef child[W];  ///< 8·W B
};
using OBBNode4 = OBBNode<4>;
static_assert(sizeof(OBBNode4) == 224, "Padding issue? The paper's OBB node is 224 B");
static_assert(sizeof(OBBNode<8>) == 448);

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

}  // namespace hb

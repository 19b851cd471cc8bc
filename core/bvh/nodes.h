// The three 4-wide node layouts of Martinek et al. 2018 (Sections 3.2, 3.3)
// with the byte counts the paper states. Fields are structure-of-arrays over
// the four children so a SIMD kernel loads one field for all four at once.
#pragma once

#include <cmath>
#include <cstdint>

#include "core/bvh/node_ref.h"
#include "core/math/vec.h"

namespace hb {

/// AABB node (Section 3.2): "an AABB consumes 128 bytes (96 bytes for the
/// bounds and 32 bytes for the four child pointers)".
struct alignas(64) AABBNode4 {
  float lower_x[4];  ///< 16 B  box minima, x, one per child
  float upper_x[4];  ///< 16 B
  float lower_y[4];  ///< 16 B
  float upper_y[4];  ///< 16 B
  float lower_z[4];  ///< 16 B
  float upper_z[4];  ///< 16 B  (96 B of bounds)
  NodeRef child[4];  ///< 32 B

  Box3f box(int i) const { return {{lower_x[i], lower_y[i], lower_z[i]}, {upper_x[i], upper_y[i], upper_z[i]}}; }
  void set_box(int i, const Box3f& b) {
    lower_x[i] = b.lower.x; lower_y[i] = b.lower.y; lower_z[i] = b.lower.z;
    upper_x[i] = b.upper.x; upper_y[i] = b.upper.y; upper_z[i] = b.upper.z;
  }
};
static_assert(sizeof(AABBNode4) == 128, "Padding issue? The paper's AABB node is 128 B");

/// OBB node (Section 3.2): "an OBB consumes almost twice as much, i.e. 224
/// bytes (192 bytes for the transformation matrices as well as 32 bytes for its
/// children)". Child i's matrix maps world space affinely onto the unit box
/// [0,1]^3 that bounds the child: p' = M·p + T. The ray parameter t is the same
/// in both spaces, so hits compare without conversion.
struct alignas(32) OBBNode4 {
  float m[3][4][4];  ///< 192 B  m[row][col][child]; col 3 is the translation T
  NodeRef child[4];  ///< 32 B
};
static_assert(sizeof(OBBNode4) == 224, "Padding issue? The paper's OBB node is 224 B");

/// Quantized AABB node (Section 3.3): "56 bytes per quantized AABB (24 bytes
/// for the bounds and 32 bytes for the four child pointers)". Child boxes are
/// 8-bit grid coordinates in the node's own box, which traversal knows from the
/// parent (it is carried on the stack): no frame is stored.
struct alignas(8) QuantNode4 {
  uint8_t lower_x[4];  ///< 4 B
  uint8_t upper_x[4];  ///< 4 B
  uint8_t lower_y[4];  ///< 4 B
  uint8_t upper_y[4];  ///< 4 B
  uint8_t lower_z[4];  ///< 4 B
  uint8_t upper_z[4];  ///< 4 B  (24 B of bounds)
  NodeRef child[4];    ///< 32 B
};
static_assert(sizeof(QuantNode4) == 56, "Padding issue? The paper's quantized node is 56 B");

/// Decoding of 8-bit coordinates on the frame [lo, hi] of one axis with 255
/// steps. Lower bounds count up from lo and upper bounds down from hi, so q = 0
/// decodes to exactly lo and q = 255 to exactly hi: a conservative code always
/// exists. Encoder and traversal call these same functions (and the build has
/// -ffp-contract=off), so the decoded box is the one the encoder checked.
inline float quant_step(float lo, float hi) { return (hi - lo) * (1.0f / 255.0f); }
inline float decode_lower(float lo, float step, uint8_t q) { return lo + float(q) * step; }
inline float decode_upper(float hi, float step, uint8_t q) { return hi - float(255 - q) * step; }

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

/// Child i's box decoded in the node's frame `frame` (the node's own box).
inline Box3f decode_child_box(const QuantNode4& n, int i, const Box3f& frame) {
  Vec3f step{quant_step(frame.lower.x, frame.upper.x), quant_step(frame.lower.y, frame.upper.y),
             quant_step(frame.lower.z, frame.upper.z)};
  return {{decode_lower(frame.lower.x, step.x, n.lower_x[i]), decode_lower(frame.lower.y, step.y, n.lower_y[i]),
           decode_lower(frame.lower.z, step.z, n.lower_z[i])},
          {decode_upper(frame.upper.x, step.x, n.upper_x[i]), decode_upper(frame.upper.y, step.y, n.upper_y[i]),
           decode_upper(frame.upper.z, step.z, n.upper_z[i])}};
}

}  // namespace hb

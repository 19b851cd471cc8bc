// The line-piece test, eight pieces at once (AVX): the paper's 2^L = 8 pieces
// of a whole curve at L = 3 fill one register. Every lane performs exactly the
// operations of the scalar intersect_piece (line_pieces.h), in the same order,
// with the same min/max argument order, and keeps the same piece, so hits are
// bit-identical to the scalar reference (tests/core/intersect/line_pieces_test.cpp
// checks it). Without AVX2 at compile time this falls back to the scalar test.
#pragma once

#include <limits>

#include "core/intersect/line_pieces.h"

#if defined(__AVX2__)
#include <immintrin.h>
#endif

namespace hb {

#if defined(__AVX2__)
inline constexpr bool kSimdPieces = true;

/// kPieceWeights in structure-of-arrays form, padded so that an 8-lane load
/// from any end point index stays inside the table.
struct PieceWeightsSoA {
  static constexpr unsigned kStride = (1u << kMaxPieceLevel) + 1 + 8;
  alignas(32) float w[kMaxPieceLevel + 1][4][kStride]{};
  constexpr PieceWeightsSoA() {
    for (unsigned L = 0; L <= kMaxPieceLevel; ++L)
      for (unsigned k = 0; k <= (1u << L); ++k) {
        const BezierWeights& b = kPieceWeights.w[L][k];
        w[L][0][k] = b.w0;
        w[L][1][k] = b.w1;
        w[L][2][k] = b.w2;
        w[L][3][k] = b.w3;
      }
  }
};
inline constexpr PieceWeightsSoA kPieceWeightsSoA{};

namespace detail {
/// w0·p[0] + w1·p[1] + w2·p[2] + w3·p[3], left to right in fused
/// multiply-adds as RayCurve::eval.
inline __m256 eval8(const float* p, __m256 w0, __m256 w1, __m256 w2, __m256 w3) {
  __m256 s = _mm256_mul_ps(w0, _mm256_set1_ps(p[0]));
  s = _mm256_fmadd_ps(w1, _mm256_set1_ps(p[1]), s);
  s = _mm256_fmadd_ps(w2, _mm256_set1_ps(p[2]), s);
  return _mm256_fmadd_ps(w3, _mm256_set1_ps(p[3]), s);
}
}  // namespace detail

/// intersect_segment, eight pieces per step. Returns the pieces tested.
[[gnu::always_inline]] inline unsigned intersect_segment_simd(const RayPrecomp& r, const RayCurve& rc, SegmentRef seg, unsigned L,
                                       Hit& hit) {
  const unsigned s = seg.level();
  const unsigned count = 1u << (L - s);
  const unsigned first = seg.offset() << (L - s);
  const float du = 1.0f / float(1u << L);
  const uint32_t curve = uint32_t(seg.curve());
  const auto& W = kPieceWeightsSoA.w[L];
  const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.0f);
  const __m256 sign = _mm256_set1_ps(-0.0f);
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  for (unsigned k0 = 0; k0 < count; k0 += 8) {
    const unsigned ka = first + k0;
    // End points a (index ka + j) and b (ka + j + 1) of the eight pieces.
    __m256 wa0 = _mm256_loadu_ps(&W[0][ka]), wa1 = _mm256_loadu_ps(&W[1][ka]);
    __m256 wa2 = _mm256_loadu_ps(&W[2][ka]), wa3 = _mm256_loadu_ps(&W[3][ka]);
    __m256 wb0 = _mm256_loadu_ps(&W[0][ka + 1]), wb1 = _mm256_loadu_ps(&W[1][ka + 1]);
    __m256 wb2 = _mm256_loadu_ps(&W[2][ka + 1]), wb3 = _mm256_loadu_ps(&W[3][ka + 1]);
    __m256 ax = detail::eval8(rc.x, wa0, wa1, wa2, wa3), ay = detail::eval8(rc.y, wa0, wa1, wa2, wa3);
    __m256 az = detail::eval8(rc.z, wa0, wa1, wa2, wa3), aw = detail::eval8(rc.w, wa0, wa1, wa2, wa3);
    __m256 bx = detail::eval8(rc.x, wb0, wb1, wb2, wb3), by = detail::eval8(rc.y, wb0, wb1, wb2, wb3);
    __m256 bz = detail::eval8(rc.z, wb0, wb1, wb2, wb3), bw = detail::eval8(rc.w, wb0, wb1, wb2, wb3);

    // intersect_piece, lane by lane.
    __m256 ex = _mm256_sub_ps(bx, ax), ey = _mm256_sub_ps(by, ay);
    __m256 len2 = _mm256_fmadd_ps(ey, ey, _mm256_mul_ps(ex, ex));
    __m256 dotp = _mm256_fmadd_ps(ay, ey, _mm256_mul_ps(ax, ex));
    __m256 v = _mm256_div_ps(_mm256_xor_ps(dotp, sign), len2);
    v = _mm256_blendv_ps(zero, v, _mm256_cmp_ps(len2, zero, _CMP_GT_OQ));
    // std::clamp(v, 0, 1): v < 0 ? 0 : (1 < v ? 1 : v), NaN kept.
    v = _mm256_blendv_ps(v, zero, _mm256_cmp_ps(v, zero, _CMP_LT_OQ));
    v = _mm256_blendv_ps(v, one, _mm256_cmp_ps(one, v, _CMP_LT_OQ));
    __m256 px = _mm256_fmadd_ps(v, ex, ax), py = _mm256_fmadd_ps(v, ey, ay);
    __m256 pz = _mm256_fmadd_ps(v, _mm256_sub_ps(bz, az), az);
    __m256 radius = _mm256_fmadd_ps(v, _mm256_sub_ps(bw, aw), aw);
    __m256 d2 = _mm256_fmadd_ps(py, py, _mm256_mul_ps(px, px));
    __m256 inside = _mm256_cmp_ps(d2, _mm256_mul_ps(radius, radius), _CMP_NGT_UQ);  // !(d2 > r²), as scalar
    __m256 t = _mm256_mul_ps(pz, _mm256_set1_ps(r.inv_dir_len));
    __m256 ok = _mm256_and_ps(inside, _mm256_and_ps(_mm256_cmp_ps(t, _mm256_set1_ps(r.ray.tnear), _CMP_GE_OQ),
                                                    _mm256_cmp_ps(t, _mm256_set1_ps(r.ray.tfar), _CMP_LE_OQ)));
    __m256i live = _mm256_cmpgt_epi32(_mm256_set1_epi32(int(count - k0)), lane);
    ok = _mm256_and_ps(ok, _mm256_castsi256_ps(live));
    // Pieces farther than the hit so far cannot replace it (at its t a tie goes
    // by curve index, so those stay); steps with only farther hits end here.
    ok = _mm256_and_ps(ok, _mm256_cmp_ps(t, _mm256_set1_ps(hit.t), _CMP_LE_OQ));
    const int mask = _mm256_movemask_ps(ok);
    if (!mask) continue;
    // intersect_segment's loop keeps the first of the closest pieces: the
    // smallest t, the lowest lane among equals (without a branch per lane),
    // if it is closer than the hit so far.
    __m256 tmin = _mm256_blendv_ps(_mm256_set1_ps(std::numeric_limits<float>::infinity()), t, ok);
    tmin = _mm256_min_ps(tmin, _mm256_permute2f128_ps(tmin, tmin, 1));
    tmin = _mm256_min_ps(tmin, _mm256_permute_ps(tmin, 0b01001110));
    tmin = _mm256_min_ps(tmin, _mm256_permute_ps(tmin, 0b10110001));
    const int best = __builtin_ctz(_mm256_movemask_ps(_mm256_and_ps(ok, _mm256_cmp_ps(t, tmin, _CMP_EQ_OQ))));
    alignas(32) float ts[8], vs[8];
    _mm256_store_ps(ts, t);
    _mm256_store_ps(vs, v);
    if (closer(ts[best], curve, hit)) {
      hit.t = ts[best];
      hit.curve = curve;
      hit.u = float(ka + unsigned(best)) * du + vs[best] * du;
    }
  }
  return count;
}
#else
inline constexpr bool kSimdPieces = false;

inline unsigned intersect_segment_simd(const RayPrecomp& r, const RayCurve& rc, SegmentRef seg, unsigned L,
                                       Hit& hit) {
  return intersect_segment(r, rc, seg, L, hit);
}
#endif

inline unsigned intersect_segment_simd(const RayPrecomp& r, const Curve& c, SegmentRef seg, unsigned L, Hit& hit) {
  return intersect_segment_simd(r, to_ray_space(r, c), seg, L, hit);
}

}  // namespace hb

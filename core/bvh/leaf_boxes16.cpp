// The 16-lane leaf tests. CMakeLists.txt compiles this file alone with
// AVX-512 enabled; it calls nothing of ours that is not inlined, so no
// function of the portable build is emitted here in AVX-512 code.
// GCC 12 warns of the AVX-512 headers' own undefined-register idiom; before
// any include, as the warnings are placed in those headers.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif
#include "core/bvh/leaf_boxes16.h"

#include <immintrin.h>

#include <cstdlib>

#include "core/bvh/leaf_boxes.h"

namespace hb {

#if defined(__AVX512F__) && defined(__AVX512VL__) && defined(__AVX512BW__) && defined(__AVX512DQ__)

bool have_leaf_tests16() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
         __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq");
}

namespace {

using V = __m512;
// As Vf's: std::min(a, b) = b < a ? b : a, which is _mm512_min_ps(b, a).
[[gnu::always_inline]] inline V vmin(V a, V b) { return _mm512_min_ps(b, a); }
[[gnu::always_inline]] inline V vmax(V a, V b) { return _mm512_max_ps(b, a); }

/// detail::slab<W> in 16 lanes.
[[gnu::always_inline]] inline unsigned slab16(V t0x, V t1x, V t0y, V t1y, V t0z, V t1z, float tnear, float tfar,
                                              float* entry) {
  const V lo = vmax(vmax(_mm512_set1_ps(tnear), vmin(t0x, t1x)), vmax(vmin(t0y, t1y), vmin(t0z, t1z)));
  const V hi = vmin(vmin(_mm512_set1_ps(tfar), vmax(t0x, t1x)), vmin(vmax(t0y, t1y), vmax(t0z, t1z)));
  if (entry) _mm512_storeu_ps(entry, lo);
  return unsigned(_mm512_cmp_ps_mask(lo, _mm512_mul_ps(hi, _mm512_set1_ps(detail::kSlabSlack)), _CMP_LE_OQ) |
                  _mm512_cmp_ps_mask(lo, hi, _CMP_LE_OQ));
}

}  // namespace

template <LeafLayout Leaf>
unsigned leaf_mask16(const uint8_t* q, unsigned n, const LeafRay& l, float tnear, float tfar, float* entry) {
  const __mmask16 live = __mmask16((1u << n) - 1u);
  // Code row j of the n segments, lanes past n zero (not read).
  auto code_bytes = [&](unsigned j) { return _mm_maskz_loadu_epi8(live, q + j * n); };
  if constexpr (Leaf == LeafLayout::boxes) {
    // leaf_box_mask.
    auto t = [&](unsigned c, int a) {
      const V v = _mm512_cvtepi32_ps(_mm512_cvtepu8_epi32(code_bytes(c)));
      return _mm512_mul_ps(_mm512_sub_ps(v, _mm512_set1_ps(l.o[a])), _mm512_set1_ps(l.d[a]));
    };
    return slab16(t(0, 0), t(3, 0), t(1, 1), t(4, 1), t(2, 2), t(5, 2), tnear, tfar, entry) & live;
  } else {
    // leaf_obb_mask.
    constexpr unsigned rotation_bytes = obb_rotation_bytes(Leaf);
    const uint8_t* q16 = q + rotation_bytes * n;
    auto bound = [&](unsigned c) {
      return _mm512_cvtepi32_ps(_mm512_cvtepi16_epi32(_mm256_maskz_loadu_epi16(live, q16 + 2 * (c * n))));
    };
    V rot[3][3];
    if constexpr (Leaf == LeafLayout::axis_obbs) {
      // detail::axis_obb_integer_rows, lane by lane.
      const __m512i hi = _mm512_cvtepu8_epi32(code_bytes(2));
      auto coordinate = [&](unsigned j, __m512i nibble) {
        const __m512i low = _mm512_slli_epi32(_mm512_cvtepu8_epi32(code_bytes(j)), 20);
        return _mm512_cvtepi32_ps(_mm512_srai_epi32(_mm512_or_si512(low, _mm512_slli_epi32(nibble, 28)), 20));
      };
      const V a = coordinate(0, hi), b = coordinate(1, _mm512_srli_epi32(hi, 4));
      const V sign = _mm512_set1_ps(-0.0f);
      const V abs_a = _mm512_andnot_ps(sign, a), abs_b = _mm512_andnot_ps(sign, b);
      const V c = _mm512_sub_ps(_mm512_sub_ps(_mm512_set1_ps(float(kAxisScale)), abs_a), abs_b);
      const __mmask16 y_axis = _mm512_cmp_ps_mask(abs_a, abs_b, _CMP_LE_OQ);  // x = (0, c, −b), else (−c, 0, a)
      rot[0][0] = a, rot[0][1] = b, rot[0][2] = c;
      rot[1][0] = _mm512_maskz_mov_ps(__mmask16(~y_axis), _mm512_xor_ps(c, sign));
      rot[1][1] = _mm512_maskz_mov_ps(y_axis, c);
      rot[1][2] = _mm512_mask_blend_ps(y_axis, a, _mm512_xor_ps(b, sign));
    } else {
      for (unsigned j = 0; j < kObbRotationBytes; ++j)
        rot[j / 3][j % 3] = _mm512_cvtepi32_ps(_mm512_cvtepi8_epi32(code_bytes(j)));
    }
    // detail::obb_third_row: products and differences, each rounded (exact here).
    auto cross = [](V a1, V b2, V a2, V b1) { return _mm512_sub_ps(_mm512_mul_ps(a1, b2), _mm512_mul_ps(a2, b1)); };
    rot[2][0] = cross(rot[0][1], rot[1][2], rot[0][2], rot[1][1]);
    rot[2][1] = cross(rot[0][2], rot[1][0], rot[0][0], rot[1][2]);
    rot[2][2] = cross(rot[0][0], rot[1][1], rot[0][1], rot[1][0]);
    V t0[3], t1[3];
    for (int row = 0; row < 3; ++row) {
      // detail::row_dot, lane by lane.
      auto row_dot = [&](const float (&v)[3]) {
        return _mm512_fmadd_ps(rot[row][2], _mm512_set1_ps(v[2]),
                               _mm512_fmadd_ps(rot[row][1], _mm512_set1_ps(v[1]),
                                               _mm512_mul_ps(rot[row][0], _mm512_set1_ps(v[0]))));
      };
      const V o = row_dot(l.o), dd = row_dot(l.d);
      const V id = _mm512_div_ps(_mm512_set1_ps(1.0f), dd);
      const V kappa = _mm512_set1_ps(detail::kBoundToRow<Leaf>[row]);
      t0[row] = _mm512_mul_ps(_mm512_fmsub_ps(bound(unsigned(row)), kappa, o), id);
      t1[row] = _mm512_mul_ps(_mm512_fmsub_ps(bound(unsigned(3 + row)), kappa, o), id);
    }
    return slab16(t0[0], t1[0], t0[1], t1[1], t0[2], t1[2], tnear, tfar, entry) & live;
  }
}

#else

bool have_leaf_tests16() { return false; }

template <LeafLayout Leaf>
unsigned leaf_mask16(const uint8_t*, unsigned, const LeafRay&, float, float, float*) {
  std::abort();  // never called: have_leaf_tests16() is false
}

#endif

template unsigned leaf_mask16<LeafLayout::boxes>(const uint8_t*, unsigned, const LeafRay&, float, float, float*);
template unsigned leaf_mask16<LeafLayout::obbs>(const uint8_t*, unsigned, const LeafRay&, float, float, float*);
template unsigned leaf_mask16<LeafLayout::axis_obbs>(const uint8_t*, unsigned, const LeafRay&, float, float, float*);

}  // namespace hb

// W float lanes in one register, Vf<4> over SSE and Vf<8> over AVX, so a
// kernel over the children of a node is written once for both widths (as
// Embree's vfloat<N>). Each operation is the one intrinsic the kernels used
// when they were written per width; min and max keep std::min's and
// std::max's operand order, which decides what a NaN lane gives.
#pragma once

#if defined(__AVX2__)
#include <immintrin.h>

#include <cstdint>
#include <cstring>

#if !defined(__FMA__)
#error "the AVX2 kernels use fused multiply-adds: build with -march=x86-64-v3 (HAIRBENCH_ISA) or add -mfma"
#endif

namespace hb {

template <int W>
struct Vf;

template <>
struct Vf<4> {
  __m128 v;
  /// From 16-byte aligned memory.
  [[gnu::always_inline]] static Vf load(const float* p) { return {_mm_load_ps(p)}; }
  [[gnu::always_inline]] static Vf broadcast(float s) { return {_mm_set1_ps(s)}; }
  /// Four 8-bit codes as floats, and 255 minus each (reads exactly 4 bytes).
  [[gnu::always_inline]] static Vf codes(const uint8_t* q) { return {_mm_cvtepi32_ps(code_lanes(q))}; }
  [[gnu::always_inline]] static Vf codes_below_255(const uint8_t* q) {
    return {_mm_cvtepi32_ps(_mm_sub_epi32(_mm_set1_epi32(255), code_lanes(q)))};
  }
  [[gnu::always_inline]] void store(float* p) const { _mm_store_ps(p, v); }  ///< 16-byte aligned
  [[gnu::always_inline]] void store_unaligned(float* p) const { _mm_storeu_ps(p, v); }

 private:
  [[gnu::always_inline]] static __m128i code_lanes(const uint8_t* q) {
    int four;
    std::memcpy(&four, q, sizeof four);
    return _mm_cvtepu8_epi32(_mm_cvtsi32_si128(four));
  }
};

template <>
struct Vf<8> {
  __m256 v;
  /// From 32-byte aligned memory.
  [[gnu::always_inline]] static Vf load(const float* p) { return {_mm256_load_ps(p)}; }
  [[gnu::always_inline]] static Vf broadcast(float s) { return {_mm256_set1_ps(s)}; }
  /// Eight 8-bit codes as floats, and 255 minus each (reads exactly 8 bytes).
  [[gnu::always_inline]] static Vf codes(const uint8_t* q) { return {_mm256_cvtepi32_ps(code_lanes(q))}; }
  [[gnu::always_inline]] static Vf codes_below_255(const uint8_t* q) {
    return {_mm256_cvtepi32_ps(_mm256_sub_epi32(_mm256_set1_epi32(255), code_lanes(q)))};
  }
  [[gnu::always_inline]] void store(float* p) const { _mm256_store_ps(p, v); }  ///< 32-byte aligned
  [[gnu::always_inline]] void store_unaligned(float* p) const { _mm256_storeu_ps(p, v); }

 private:
  [[gnu::always_inline]] static __m256i code_lanes(const uint8_t* q) {
    return _mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(q)));
  }
};

// ---- four lanes --------------------------------------------------------------

[[gnu::always_inline]] inline Vf<4> operator+(Vf<4> a, Vf<4> b) { return {_mm_add_ps(a.v, b.v)}; }
[[gnu::always_inline]] inline Vf<4> operator-(Vf<4> a, Vf<4> b) { return {_mm_sub_ps(a.v, b.v)}; }
[[gnu::always_inline]] inline Vf<4> operator*(Vf<4> a, Vf<4> b) { return {_mm_mul_ps(a.v, b.v)}; }
[[gnu::always_inline]] inline Vf<4> operator/(Vf<4> a, Vf<4> b) { return {_mm_div_ps(a.v, b.v)}; }
/// −a by its sign bit, as scalar negation does (NaN lanes included).
[[gnu::always_inline]] inline Vf<4> operator-(Vf<4> a) { return {_mm_xor_ps(a.v, _mm_set1_ps(-0.0f))}; }
/// std::min(a, b) = b < a ? b : a, which is _mm_min_ps(b, a); max likewise.
[[gnu::always_inline]] inline Vf<4> min(Vf<4> a, Vf<4> b) { return {_mm_min_ps(b.v, a.v)}; }
[[gnu::always_inline]] inline Vf<4> max(Vf<4> a, Vf<4> b) { return {_mm_max_ps(b.v, a.v)}; }
/// a·b + c and −(a·b) + c, rounded once (as std::fma).
[[gnu::always_inline]] inline Vf<4> fmadd(Vf<4> a, Vf<4> b, Vf<4> c) { return {_mm_fmadd_ps(a.v, b.v, c.v)}; }
[[gnu::always_inline]] inline Vf<4> fnmadd(Vf<4> a, Vf<4> b, Vf<4> c) { return {_mm_fnmadd_ps(a.v, b.v, c.v)}; }
/// Lane masks: all ones where a ≤ b (false for NaN), and their union.
[[gnu::always_inline]] inline Vf<4> operator<=(Vf<4> a, Vf<4> b) { return {_mm_cmple_ps(a.v, b.v)}; }
[[gnu::always_inline]] inline Vf<4> operator|(Vf<4> a, Vf<4> b) { return {_mm_or_ps(a.v, b.v)}; }
/// Bit i: the sign bit of lane i (of a mask, whether it is set).
[[gnu::always_inline]] inline int movemask(Vf<4> a) { return _mm_movemask_ps(a.v); }

// ---- eight lanes ---------------------------------------------------------------

[[gnu::always_inline]] inline Vf<8> operator+(Vf<8> a, Vf<8> b) { return {_mm256_add_ps(a.v, b.v)}; }
[[gnu::always_inline]] inline Vf<8> operator-(Vf<8> a, Vf<8> b) { return {_mm256_sub_ps(a.v, b.v)}; }
[[gnu::always_inline]] inline Vf<8> operator*(Vf<8> a, Vf<8> b) { return {_mm256_mul_ps(a.v, b.v)}; }
[[gnu::always_inline]] inline Vf<8> operator/(Vf<8> a, Vf<8> b) { return {_mm256_div_ps(a.v, b.v)}; }
[[gnu::always_inline]] inline Vf<8> operator-(Vf<8> a) { return {_mm256_xor_ps(a.v, _mm256_set1_ps(-0.0f))}; }
[[gnu::always_inline]] inline Vf<8> min(Vf<8> a, Vf<8> b) { return {_mm256_min_ps(b.v, a.v)}; }
[[gnu::always_inline]] inline Vf<8> max(Vf<8> a, Vf<8> b) { return {_mm256_max_ps(b.v, a.v)}; }
[[gnu::always_inline]] inline Vf<8> fmadd(Vf<8> a, Vf<8> b, Vf<8> c) { return {_mm256_fmadd_ps(a.v, b.v, c.v)}; }
[[gnu::always_inline]] inline Vf<8> fnmadd(Vf<8> a, Vf<8> b, Vf<8> c) { return {_mm256_fnmadd_ps(a.v, b.v, c.v)}; }
[[gnu::always_inline]] inline Vf<8> operator<=(Vf<8> a, Vf<8> b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_LE_OQ)}; }
[[gnu::always_inline]] inline Vf<8> operator|(Vf<8> a, Vf<8> b) { return {_mm256_or_ps(a.v, b.v)}; }
[[gnu::always_inline]] inline int movemask(Vf<8> a) { return _mm256_movemask_ps(a.v); }

}  // namespace hb
#endif

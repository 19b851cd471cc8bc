// The lane types of core/math/simd.h against scalar arithmetic, lane by lane
// and bit for bit, on random values with NaN, infinities and signed zeros
// among them: min and max return what std::min and std::max return for the
// same operand order (so a NaN operand gives the same lane), ≤ is false for
// NaN, negation flips only the sign bit, fmadd rounds once as std::fma, and
// 8-bit codes load as their values and 255 minus them.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include "core/math/random.h"
#include "core/math/simd.h"

namespace hb {
namespace {

#if defined(__AVX2__)
uint32_t bits(float x) { return std::bit_cast<uint32_t>(x); }

template <int W>
void check_lanes() {
  using V = Vf<W>;
  Rng rng(3, W);
  const float special[] = {NAN, -NAN, INFINITY, -INFINITY, 0.0f, -0.0f, 1.0f};
  auto value = [&] { return rng.below(4) == 0 ? special[rng.below(7)] : rng.uniform(-4, 4); };
  for (int trial = 0; trial < 5000; ++trial) {
    alignas(32) float a[W], b[W], c[W];
    for (int i = 0; i < W; ++i) a[i] = value(), b[i] = value(), c[i] = value();
    const V va = V::load(a), vb = V::load(b), vc = V::load(c);
    alignas(32) float mn[W], mx[W], neg[W], fm[W], fnm[W], sum[W], diff[W], prod[W], quot[W];
    min(va, vb).store(mn), max(va, vb).store(mx), (-va).store(neg);
    fmadd(va, vb, vc).store(fm), fnmadd(va, vb, vc).store(fnm);
    (va + vb).store(sum), (va - vb).store(diff), (va * vb).store(prod), (va / vb).store(quot);
    const int le = movemask(va <= vb), le_or = movemask((va <= vb) | (vb <= vc));
    for (int i = 0; i < W; ++i) {
      SCOPED_TRACE(testing::Message() << "trial " << trial << " lane " << i << ": " << a[i] << ", " << b[i]);
      EXPECT_EQ(bits(mn[i]), bits(std::min(a[i], b[i])));
      EXPECT_EQ(bits(mx[i]), bits(std::max(a[i], b[i])));
      EXPECT_EQ(bits(neg[i]), bits(a[i]) ^ 0x80000000u);
      EXPECT_EQ(bool(le & (1 << i)), a[i] <= b[i]);
      EXPECT_EQ(bool(le_or & (1 << i)), a[i] <= b[i] || b[i] <= c[i]);
      // NaN results compare as NaN: their payload is the hardware's.
      auto same = [](float x, float y) { return std::isnan(x) ? std::isnan(y) : bits(x) == bits(y); };
      EXPECT_TRUE(same(fm[i], std::fma(a[i], b[i], c[i])));
      EXPECT_TRUE(same(fnm[i], std::fma(-a[i], b[i], c[i])));
      EXPECT_TRUE(same(sum[i], a[i] + b[i]));
      EXPECT_TRUE(same(diff[i], a[i] - b[i]));
      EXPECT_TRUE(same(prod[i], a[i] * b[i]));
      EXPECT_TRUE(same(quot[i], a[i] / b[i]));
    }
  }
  // A NaN in min's and max's second operand gives the first, as std::min's b < a does.
  alignas(32) float one[W], nan[W], out[W];
  std::fill(one, one + W, 1.0f), std::fill(nan, nan + W, NAN);
  min(V::load(one), V::load(nan)).store(out);
  EXPECT_EQ(out[0], 1.0f);
  max(V::load(one), V::load(nan)).store(out);
  EXPECT_EQ(out[W - 1], 1.0f);
  min(V::load(nan), V::load(one)).store(out);
  EXPECT_TRUE(std::isnan(out[0]));
}

template <int W>
void check_codes() {
  uint8_t q[16];
  Rng rng(4, W);
  for (int trial = 0; trial < 200; ++trial) {
    for (uint8_t& x : q) x = uint8_t(rng.below(256));
    if (trial == 0) q[0] = 0, q[1] = 255;
    alignas(32) float v[W], nv[W], u[W];
    Vf<W>::codes(q).store(v), Vf<W>::codes_below_255(q).store(nv);
    Vf<W>::broadcast(float(q[2])).store_unaligned(u);
    for (int i = 0; i < W; ++i) {
      EXPECT_EQ(v[i], float(q[i])) << "trial " << trial;
      EXPECT_EQ(nv[i], float(255 - q[i])) << "trial " << trial;
      EXPECT_EQ(u[i], float(q[2]));
    }
  }
}

TEST(Simd, LanesEqualScalar4Wide) { check_lanes<4>(); }
TEST(Simd, LanesEqualScalar8Wide) { check_lanes<8>(); }
TEST(Simd, CodesLoadAsTheirValues) {
  check_codes<4>();
  check_codes<8>();
}
#endif

}  // namespace
}  // namespace hb

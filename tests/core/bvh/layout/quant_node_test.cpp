// The quantized nodes' SIMD child tests against their scalar references, 4-
// and 8-wide, the paper's node (decoded in its parent's frame) and the framed
// one: the same children at bit-identical entry distances and the same
// decoded boxes, for random codes and rays; and the codes of framed nodes,
// conservative and tight.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/bvh/layout/quant_node.h"
#include "tests/core/bvh/layout/random_nodes.h"

namespace hb {
namespace {

#if defined(__AVX2__)
template <int W>
void check() {
  test::for_trials<W>([](Rng& rng, int trial, int live) {
    QuantNode<W> quant{};
    test::random_children(quant.child, live, trial);
    const Box3f frame = test::random_box(rng);
    for (int i = 0; i < W; ++i) {  // any codes in the frame
      uint8_t q[6];
      for (uint8_t& x : q) x = uint8_t(rng.below(256));
      quant.lower_x[i] = std::min(q[0], q[3]), quant.upper_x[i] = std::max(q[0], q[3]);
      quant.lower_y[i] = std::min(q[1], q[4]), quant.upper_y[i] = std::max(q[1], q[4]);
      quant.lower_z[i] = std::min(q[2], q[5]), quant.upper_z[i] = std::max(q[2], q[5]);
    }
    // Framed: the same codes, on the frame's grid.
    FramedQuantNode<W> framed{};
    framed.q = quant;
    for (int a = 0; a < 3; ++a)
      framed.start[a] = frame.lower[a], framed.step[a] = framed_step(frame.lower[a], frame.upper[a]);
    const RayPrecomp r(test::random_ray(rng));
    const float tfar = r.ray.tfar;

    DecodedBoxes<W> bs, bc;
    const ChildHits<W> qs = intersect_children_simd(quant, frame, r, tfar, bs);
    test::expect_same<W>(qs, intersect_children_scalar(quant, frame, r, tfar, bc), trial);
    test::expect_same_boxes<W>(bs, bc, live, trial);

    DecodedBoxes<W> fs, fc;
    const ChildHits<W> qf = intersect_children_simd(framed, r, tfar, fs);
    test::expect_same<W>(qf, intersect_children_scalar(framed, r, tfar, fc), trial);
    test::expect_same_boxes<W>(fs, fc, live, trial);
    for (int i = 0; i < live; ++i) {
      const Box3f a = fs.box(i), c = decode_child_box(framed, i);
      EXPECT_EQ(std::memcmp(&a, &c, sizeof(Box3f)), 0) << "framed test and decode_child_box differ, trial " << trial;
    }
    return __builtin_popcount(unsigned(qs.mask)) + __builtin_popcount(unsigned(qf.mask));
  });
}

TEST(QuantNode, SimdEqualsScalarBitForBit4Wide) { check<4>(); }
TEST(QuantNode, SimdEqualsScalarBitForBit8Wide) { check<8>(); }
#endif

// A framed node's grid reaches its upper bound at code 255, and each bound's
// code is the tightest that holds it: lower codes decode at or below their
// value (one more would not), upper codes at or above (one less would not).
TEST(QuantNode, FramedCodesHoldTheirBoundsTightly) {
  Rng rng(11, 0);
  for (int trial = 0; trial < 2000; ++trial) {
    const float scale = std::ldexp(1.0f, int(rng.below(40)) - 20);
    const float lo = rng.uniform(-1, 1) * scale;
    const float hi = trial % 50 == 0 ? lo : lo + rng.uniform(0, 2) * scale;  // flat axes too
    const float step = framed_step(lo, hi);
    ASSERT_GE(step, 0.0f);
    EXPECT_EQ(decode_framed(lo, step, 0), lo);
    EXPECT_GE(decode_framed(lo, step, 255), hi) << "trial " << trial;
    for (int k = 0; k < 8; ++k) {
      const float v = k == 0 ? lo : (k == 1 ? hi : rng.uniform(lo, hi));
      const uint8_t l = encode_lower(lo, step, v), u = encode_framed_upper(lo, step, v);
      EXPECT_LE(decode_framed(lo, step, l), v) << "trial " << trial;
      EXPECT_GE(decode_framed(lo, step, u), v) << "trial " << trial;
      if (!(step > 0.0f)) continue;  // a flat axis: every code decodes to lo
      if (l < 255) { EXPECT_GT(decode_framed(lo, step, uint8_t(l + 1)), v) << "trial " << trial; }
      if (u > 0) { EXPECT_LT(decode_framed(lo, step, uint8_t(u - 1)), v) << "trial " << trial; }
    }
  }
}

}  // namespace
}  // namespace hb

// The builder's SSE bounds of a primitive in a frame equal the scalar
// definition, pad_bounds(bounds_in(...)), bit for bit.
#include <gtest/gtest.h>

#include <bit>

#include "core/bvh/build_prim.h"
#include "tests/test_util.h"

namespace hb {
namespace {

TEST(BuildPrim, BoundsInAFrameEqualTheScalarDefinitionBitForBit) {
  Rng rng(3);
  auto same = [](float a, float b) { return std::bit_cast<uint32_t>(a) == std::bit_cast<uint32_t>(b); };
  for (int trial = 0; trial < 5000; ++trial) {
    BuildPrim p;
    p.cp = test::random_curve(rng);
    if (trial % 7 == 0) p.cp.cp[2] = p.cp.cp[1] = p.cp.cp[0];  // repeated points, zero coordinates
    if (trial % 11 == 0) p.cp.cp[0].x = p.cp.cp[3].x = 0.0f;
    Frame f = trial % 5 == 0 ? Frame{} : Frame::from_z(test::random_vec(rng, -1, 1));
    Box3f a = prim_bounds_in(p, f), b = pad_bounds(bounds_in(p.cp, f));
    for (int k = 0; k < 3; ++k) {
      ASSERT_TRUE(same(a.lower[k], b.lower[k])) << trial << " lower " << k << ": " << a.lower[k] << " vs " << b.lower[k];
      ASSERT_TRUE(same(a.upper[k], b.upper[k])) << trial << " upper " << k << ": " << a.upper[k] << " vs " << b.upper[k];
    }
  }
}

}  // namespace
}  // namespace hb

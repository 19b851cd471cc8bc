// The pieces every layout's SIMD child test shares (core/bvh/layout/child_test.h):
// the occupancy mask has bit i exactly when child i is not an empty slot, and
// the W-lane slab test accepts the lanes the scalar one does, at the same
// distances, for random distances with NaN and infinite ones among them.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>

#include "tests/core/bvh/layout/random_nodes.h"

namespace hb {
namespace {

#if defined(__AVX2__)
template <int W>
void check_live_children() {
  for (int pattern = 0; pattern < (1 << W); ++pattern)
    for (int pick = 0; pick < test::kUsedCount; ++pick) {
      NodeRef child[W];
      for (int i = 0; i < W; ++i)
        if (pattern & (1 << i)) child[i] = test::kUsed[(pick + i) % test::kUsedCount];
      EXPECT_EQ(detail::live_children(child), pattern) << "pattern " << pattern << " pick " << pick;
    }
}

TEST(ChildTest, LiveChildrenMarksExactlyTheNonEmptySlots) {
  check_live_children<4>();
  check_live_children<8>();
}

template <int W>
void check_slab() {
  Rng rng(5, W);
  const float special[] = {NAN, INFINITY, -INFINITY, 0.0f, -0.0f};
  for (int trial = 0; trial < 20000; ++trial) {
    alignas(32) float t[6][W];
    for (auto& axis : t)
      for (float& x : axis) x = rng.below(6) == 0 ? special[rng.below(5)] : rng.uniform(-2, 2);
    const float tnear = rng.uniform(-1, 1), tfar = rng.below(4) == 0 ? INFINITY : rng.uniform(-1, 3);
    alignas(32) float entry[W];
    const int mask = detail::slab<W>(Vf<W>::load(t[0]), Vf<W>::load(t[1]), Vf<W>::load(t[2]), Vf<W>::load(t[3]),
                                     Vf<W>::load(t[4]), Vf<W>::load(t[5]), tnear, tfar, entry);
    for (int i = 0; i < W; ++i) {
      float want;
      const bool hit = detail::slab(t[0][i], t[1][i], t[2][i], t[3][i], t[4][i], t[5][i], tnear, tfar, want);
      ASSERT_EQ(bool(mask & (1 << i)), hit) << "trial " << trial << " lane " << i;
      EXPECT_EQ(std::bit_cast<uint32_t>(entry[i]), std::bit_cast<uint32_t>(want)) << "trial " << trial;
    }
  }
}

TEST(ChildTest, SlabLanesEqualScalarSlab) {
  check_slab<4>();
  check_slab<8>();
}
#endif

}  // namespace
}  // namespace hb

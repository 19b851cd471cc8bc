// The order traversal visits found children in (core/bvh/traverse/child_order.h): the
// sorting networks over entry_key order the children by entry distance with
// ties in child order, as a stable sort does, for every count of children.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "core/bvh/traversal.h"
#include "core/math/random.h"

namespace hb {
namespace {

template <int N>
void check_networks() {
  Rng rng(11, N);
  // Few distinct values, so ties are common; signed zeros and negatives among them.
  const float values[] = {-1.5f, -0.0f, 0.0f, 0.25f, 0.25f, 3.0f, 1e30f, std::numeric_limits<float>::infinity()};
  for (int trial = 0; trial < 20000; ++trial) {
    const int n = 1 + int(rng.below(N));
    float entry[N];
    for (int i = 0; i < n; ++i) entry[i] = values[rng.below(8)];
    uint64_t key[N];
    for (int i = 0; i < N; ++i) key[i] = i < n ? detail::entry_key(entry[i], i) : ~uint64_t(0);
    detail::sort_keys(key);
    int want[N];
    std::iota(want, want + n, 0);
    std::stable_sort(want, want + n, [&](int a, int b) { return entry[a] < entry[b]; });
    for (int i = 0; i < n; ++i) ASSERT_EQ(int(uint32_t(key[i])), want[i]) << "trial " << trial << ", place " << i;
    for (int i = n; i < N; ++i) ASSERT_EQ(key[i], ~uint64_t(0)) << "padding stays behind";
  }
}

TEST(TraversalOrder, SortingNetworksOrderAsAStableSortByEntry4) { check_networks<4>(); }
TEST(TraversalOrder, SortingNetworksOrderAsAStableSortByEntry8) { check_networks<8>(); }

}  // namespace
}  // namespace hb

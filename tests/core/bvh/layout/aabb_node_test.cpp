// The AABB node's SIMD child test against its scalar reference, 4- and
// 8-wide: the same children at bit-identical entry distances, for random
// nodes and rays.
#include <gtest/gtest.h>

#include "core/bvh/layout/aabb_node.h"
#include "tests/core/bvh/layout/random_nodes.h"

namespace hb {
namespace {

#if defined(__AVX2__)
template <int W>
void check() {
  test::for_trials<W>([](Rng& rng, int trial, int live) {
    AABBNode<W> n{};
    test::random_children(n.child, live, trial);
    for (int i = 0; i < W; ++i) n.set_box(i, test::random_box(rng));
    const RayPrecomp r(test::random_ray(rng));
    const ChildHits<W> h = intersect_children_simd(n, r, r.ray.tfar);
    test::expect_same<W>(h, intersect_children_scalar(n, r, r.ray.tfar), trial);
    return __builtin_popcount(unsigned(h.mask));
  });
}

TEST(AABBNode, SimdEqualsScalarBitForBit4Wide) { check<4>(); }
TEST(AABBNode, SimdEqualsScalarBitForBit8Wide) { check<8>(); }
#endif

}  // namespace
}  // namespace hb

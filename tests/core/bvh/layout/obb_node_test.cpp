// The OBB node's SIMD child test against its scalar reference, 4- and 8-wide:
// the same children at bit-identical entry distances, and the same rays in
// the children's unit boxes, for random oriented boxes and rays.
#include <gtest/gtest.h>

#include <bit>

#include "core/bvh/layout/obb_node.h"
#include "core/bvh/node_writer.h"
#include "tests/core/bvh/layout/random_nodes.h"

namespace hb {
namespace {

#if defined(__AVX2__)
template <int W>
void check() {
  test::for_trials<W>([](Rng& rng, int trial, int live) {
    OBBNode<W> n{};
    test::random_children(n.child, live, trial);
    for (int i = 0; i < W; ++i) {
      // The box in a random frame.
      float m[3][4];
      const Frame f = Frame::from_z(Vec3f{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(0.1f, 1)});
      obb_to_unit_box({f, test::random_box(rng)}, m);
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 4; ++k) n.m[r][k][i] = m[r][k];
    }
    const RayPrecomp r(test::random_ray(rng));
    UnitRays<W> us, uc;
    const ChildHits<W> h = intersect_children_simd(n, r, r.ray.tfar, &us);
    test::expect_same<W>(h, intersect_children_scalar(n, r, r.ray.tfar, &uc), trial);
    auto bits = [](float x) { return std::bit_cast<uint32_t>(x); };
    for (int i = 0; i < live; ++i)
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(bits(us.o[k][i]), bits(uc.o[k][i])) << "trial " << trial;
        EXPECT_EQ(bits(us.dir[k][i]), bits(uc.dir[k][i])) << "trial " << trial;
        EXPECT_EQ(bits(us.inv_dir[k][i]), bits(uc.inv_dir[k][i])) << "trial " << trial;
      }
    return __builtin_popcount(unsigned(h.mask));
  });
}

TEST(OBBNode, SimdEqualsScalarBitForBit4Wide) { check<4>(); }
TEST(OBBNode, SimdEqualsScalarBitForBit8Wide) { check<8>(); }
#endif

}  // namespace
}  // namespace hb

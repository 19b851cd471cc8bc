// The SIMD node tests against the scalar reference, 4- and 8-wide: the same
// children with bit-identical entry distances (and rays in the children's unit
// boxes), for random nodes and rays, rays in slab planes included; the
// occupancy mask: bit i exactly when child i is not an empty slot; and the
// codes of framed quantized nodes, conservative and tight.
#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <iterator>

#include "core/bvh/node_tests.h"
#include "core/bvh/node_writer.h"
#include "core/math/random.h"

namespace hb {
namespace {

#if defined(__AVX2__)
const NodeRef kUsed[] = {NodeRef::node(NodeType::aabb, 0), NodeRef::node(NodeType::obb, (uint64_t(1) << 60) - 1),
                         NodeRef::node(NodeType::quant, 12345), NodeRef::leaf(0, 1),
                         NodeRef::leaf((uint64_t(1) << 56) - 1, NodeRef::kMaxLeafSize),
                         // obb4 (5) shares bit 2 with empty (4): the compare must tell them apart.
                         NodeRef::node(NodeType::obb4, 77), NodeRef::node(NodeType::quant_framed, 9)};
constexpr int kUsedCount = int(std::size(kUsed));

template <int W>
void check_live_children() {
  for (int pattern = 0; pattern < (1 << W); ++pattern)
    for (int pick = 0; pick < kUsedCount; ++pick) {
      NodeRef child[W];
      for (int i = 0; i < W; ++i)
        if (pattern & (1 << i)) child[i] = kUsed[(pick + i) % kUsedCount];
      EXPECT_EQ(detail::live_children(child), pattern) << "pattern " << pattern << " pick " << pick;
    }
}

TEST(NodeTests, LiveChildrenMarksExactlyTheNonEmptySlots) {
  check_live_children<4>();
  check_live_children<8>();
}

Box3f random_box(Rng& rng) {
  Vec3f a{rng.uniform(-1, 0), rng.uniform(-1, 0), rng.uniform(-1, 0)};
  Vec3f e{rng.uniform(0, 2), rng.uniform(0, 2), rng.uniform(0, 2)};
  if (rng.below(8) == 0) e.y = 0;  // flat boxes
  return {a, a + e};
}

Ray random_ray(Rng& rng) {
  Ray r;
  r.org = {rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3)};
  // Aimed near the origin, where the boxes are.
  r.dir = Vec3f{rng.uniform(-0.5f, 0.5f), rng.uniform(-0.5f, 0.5f), rng.uniform(-0.5f, 0.5f)} - r.org;
  for (int a = 0; a < 3; ++a)
    if (rng.below(6) == 0) r.dir[a] = 0;  // in a slab's plane
  if (r.dir.x == 0 && r.dir.y == 0 && r.dir.z == 0) r.dir.x = 1;
  r.tfar = rng.below(3) == 0 ? std::numeric_limits<float>::infinity() : rng.uniform(0, 6);
  return r;
}

template <int W>
void expect_same(const ChildHits<W>& simd, const ChildHits<W>& scalar, int trial) {
  ASSERT_EQ(simd.mask, scalar.mask) << "trial " << trial;
  for (int m = simd.mask; m; m &= m - 1) {
    const int i = __builtin_ctz(m);
    EXPECT_EQ(std::memcmp(&simd.entry[i], &scalar.entry[i], sizeof(float)), 0) << "trial " << trial << " child " << i;
  }
}

template <int W>
void check_node_tests() {
  Rng rng(7, W);
  int entered = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const int live = 1 + int(rng.below(W));
    AABBNode<W> aabb{};
    QuantNode<W> quant{};
    FramedQuantNode<W> framed{};
    OBBNode<W> obb{};
    const Box3f frame = random_box(rng);
    for (int i = 0; i < W; ++i) {
      const NodeRef ref = i < live ? kUsed[(trial + i) % 5] : NodeRef{};
      aabb.child[i] = quant.child[i] = obb.child[i] = ref;
      const Box3f b = random_box(rng);
      aabb.set_box(i, b);
      // Quantized: any codes in the frame.
      uint8_t q[6];
      for (uint8_t& x : q) x = uint8_t(rng.below(256));
      quant.lower_x[i] = std::min(q[0], q[3]), quant.upper_x[i] = std::max(q[0], q[3]);
      quant.lower_y[i] = std::min(q[1], q[4]), quant.upper_y[i] = std::max(q[1], q[4]);
      quant.lower_z[i] = std::min(q[2], q[5]), quant.upper_z[i] = std::max(q[2], q[5]);
      // Oriented: the box in a random frame.
      float m[3][4];
      obb_to_unit_box({Frame::from_z(Vec3f{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(0.1f, 1)}), b}, m);
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 4; ++k) obb.m[r][k][i] = m[r][k];
    }
    // Framed: the same codes, on the frame's grid.
    framed.q = quant;
    for (int a = 0; a < 3; ++a)
      framed.start[a] = frame.lower[a], framed.step[a] = framed_step(frame.lower[a], frame.upper[a]);
    const RayPrecomp r(random_ray(rng));
    const float tfar = r.ray.tfar;
    expect_same<W>(intersect_children_simd(aabb, r, tfar), intersect_children_scalar(aabb, r, tfar), trial);
    DecodedBoxes<W> bs, bc;
    const ChildHits<W> qs = intersect_children_simd(quant, frame, r, tfar, bs);
    expect_same<W>(qs, intersect_children_scalar(quant, frame, r, tfar, bc), trial);
    for (int i = 0; i < live; ++i) {
      const Box3f a = bs.box(i), b = bc.box(i);
      EXPECT_EQ(std::memcmp(&a, &b, sizeof(Box3f)), 0) << "decoded boxes differ, trial " << trial << " child " << i;
    }
    DecodedBoxes<W> fs, fc;
    const ChildHits<W> qf = intersect_children_simd(framed, r, tfar, fs);
    expect_same<W>(qf, intersect_children_scalar(framed, r, tfar, fc), trial);
    for (int i = 0; i < live; ++i) {
      const Box3f a = fs.box(i), b = fc.box(i), c = decode_child_box(framed, i);
      EXPECT_EQ(std::memcmp(&a, &b, sizeof(Box3f)), 0) << "decoded framed boxes differ, trial " << trial;
      EXPECT_EQ(std::memcmp(&a, &c, sizeof(Box3f)), 0) << "framed test and decode_child_box differ, trial " << trial;
    }
    entered += __builtin_popcount(unsigned(qf.mask));
    UnitRays<W> us, uc;
    const ChildHits<W> os = intersect_children_simd(obb, r, tfar, &us);
    expect_same<W>(os, intersect_children_scalar(obb, r, tfar, &uc), trial);
    for (int i = 0; i < live; ++i)
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(std::bit_cast<uint32_t>(us.o[k][i]), std::bit_cast<uint32_t>(uc.o[k][i])) << "trial " << trial;
        EXPECT_EQ(std::bit_cast<uint32_t>(us.dir[k][i]), std::bit_cast<uint32_t>(uc.dir[k][i])) << "trial " << trial;
        EXPECT_EQ(std::bit_cast<uint32_t>(us.inv_dir[k][i]), std::bit_cast<uint32_t>(uc.inv_dir[k][i]))
            << "trial " << trial;
      }
    entered += __builtin_popcount(unsigned(os.mask)) + __builtin_popcount(unsigned(qs.mask));
  }
  EXPECT_GT(entered, 1000) << "rays must enter boxes often for the comparison to mean something";
}

TEST(NodeTests, SimdEqualsScalarBitForBit4Wide) { check_node_tests<4>(); }
TEST(NodeTests, SimdEqualsScalarBitForBit8Wide) { check_node_tests<8>(); }
#endif

// A framed node's grid reaches its upper bound at code 255, and each bound's
// code is the tightest that holds it: lower codes decode at or below their
// value (one more would not), upper codes at or above (one less would not).
TEST(NodeTests, FramedCodesHoldTheirBoundsTightly) {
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
      if (l < 255) EXPECT_GT(decode_framed(lo, step, uint8_t(l + 1)), v) << "trial " << trial;
      if (u > 0) EXPECT_LT(decode_framed(lo, step, uint8_t(u - 1)), v) << "trial " << trial;
    }
  }
}

}  // namespace
}  // namespace hb

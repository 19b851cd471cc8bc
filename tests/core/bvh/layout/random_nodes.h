// What the layout tests share: child references of every type, random boxes
// and rays around them (rays in slab planes included), and the comparison of
// a SIMD child test's hits with the scalar reference's, bit for bit.
#pragma once

#include <gtest/gtest.h>

#include <cstring>
#include <iterator>
#include <limits>

#include "core/bvh/layout/child_test.h"
#include "core/math/random.h"

namespace hb::test {

inline const NodeRef kUsed[] = {NodeRef::node(NodeType::aabb, 0), NodeRef::node(NodeType::obb, (uint64_t(1) << 60) - 1),
                                NodeRef::node(NodeType::quant, 12345), NodeRef::leaf(0, 1),
                                NodeRef::leaf((uint64_t(1) << 56) - 1, NodeRef::kMaxLeafSize),
                                // obb4 (5) shares bit 2 with empty (4): the compare must tell them apart.
                                NodeRef::node(NodeType::obb4, 77), NodeRef::node(NodeType::quant_framed, 9)};
inline constexpr int kUsedCount = int(std::size(kUsed));

/// Slots 0 … live − 1 hold references (of the first five types, by trial), the rest are empty.
template <int W>
void random_children(NodeRef (&child)[W], int live, int trial) {
  for (int i = 0; i < W; ++i) child[i] = i < live ? kUsed[(trial + i) % 5] : NodeRef{};
}

inline Box3f random_box(Rng& rng) {
  Vec3f a{rng.uniform(-1, 0), rng.uniform(-1, 0), rng.uniform(-1, 0)};
  Vec3f e{rng.uniform(0, 2), rng.uniform(0, 2), rng.uniform(0, 2)};
  if (rng.below(8) == 0) e.y = 0;  // flat boxes
  return {a, a + e};
}

inline Ray random_ray(Rng& rng) {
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

/// The same children entered, at bit-identical distances.
template <int W>
void expect_same(const ChildHits<W>& simd, const ChildHits<W>& scalar, int trial) {
  ASSERT_EQ(simd.mask, scalar.mask) << "trial " << trial;
  for (int m = simd.mask; m; m &= m - 1) {
    const int i = __builtin_ctz(m);
    EXPECT_EQ(std::memcmp(&simd.entry[i], &scalar.entry[i], sizeof(float)), 0) << "trial " << trial << " child " << i;
  }
}

/// Each decoded box of the live children, bit for bit.
template <int W>
void expect_same_boxes(const DecodedBoxes<W>& simd, const DecodedBoxes<W>& scalar, int live, int trial) {
  for (int i = 0; i < live; ++i) {
    const Box3f a = simd.box(i), b = scalar.box(i);
    EXPECT_EQ(std::memcmp(&a, &b, sizeof(Box3f)), 0) << "decoded boxes differ, trial " << trial << " child " << i;
  }
}

/// Runs `one(rng, trial, live)` for random trials of `live` (1 … W) children
/// each; `one` returns how many children its ray entered, which must be often
/// for a comparison of hits to mean something.
template <int W, class One>
void for_trials(One one) {
  Rng rng(7, W);
  int entered = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const int live = 1 + int(rng.below(W));
    entered += one(rng, trial, live);
  }
  EXPECT_GT(entered, 300);
}

}  // namespace hb::test

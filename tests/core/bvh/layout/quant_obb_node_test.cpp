// The quantized OBB node: its ray rotation (the one both kernels call) against
// the scalar rotation the writer and the invariants use, bit for bit; a
// point's t kept by the rotation; and a node written around known boxes
// finds the child whose box a ray's point lies in.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "core/bvh/layout/quant_obb_node.h"
#include "core/math/random.h"
#include "tests/core/bvh/layout/random_nodes.h"

namespace hb {
namespace {

Frame random_frame(Rng& rng) {
  return Frame::from_z({rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)});
}

TEST(QuantObbNode, RotatedRayIsTheScalarRotationBitForBit) {
  Rng rng(5, 0);
  for (int trial = 0; trial < 2000; ++trial) {
    QuantOBBNode<8> n{};
    rotation_of(random_frame(rng), n.rot);
    const RayPrecomp r(test::random_ray(rng));
    const RayPrecomp local = rotated_ray(r, n);
    const Vec3f o = rotate_into(n.rot, r.ray.org), d = rotate_into(n.rot, r.ray.dir);
    EXPECT_EQ(std::memcmp(&local.ray.org, &o, sizeof o), 0) << "trial " << trial;
    EXPECT_EQ(std::memcmp(&local.ray.dir, &d, sizeof d), 0) << "trial " << trial;
    for (int a = 0; a < 3; ++a) EXPECT_EQ(local.inv_dir[a], 1.0f / d[a]) << "trial " << trial;
    EXPECT_EQ(local.ray.tnear, r.ray.tnear);
    EXPECT_EQ(local.ray.tfar, r.ray.tfar);
    // A linear map: the point at t on the world ray is the point at t on the rotated one.
    const float t = rng.uniform(0, 4);
    const Vec3f p = rotate_into(n.rot, r.ray.org + r.ray.dir * t), q = local.ray.org + local.ray.dir * t;
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(p[a], q[a], 1e-5f * (1.0f + std::fabs(p[a]))) << "trial " << trial;
  }
}

// A node whose children are small boxes, in a random frame, around points of
// a ray: the child around the point at t is entered, no later than t.
TEST(QuantObbNode, FindsTheChildAroundARaysPoint) {
  Rng rng(9, 0);
  for (int trial = 0; trial < 500; ++trial) {
    QuantOBBNode<8> n{};
    rotation_of(random_frame(rng), n.rot);
    Ray ray = test::random_ray(rng);
    ray.tfar = std::numeric_limits<float>::infinity();  // every child's point within reach
    const RayPrecomp r(ray);
    Box3f boxes[8], all;
    float ts[8];
    for (int i = 0; i < 8; ++i) {
      ts[i] = rng.uniform(0.5f, 3.0f);
      const Vec3f c = rotate_into(n.rot, r.ray.org + r.ray.dir * ts[i]);
      const Vec3f h{rng.uniform(0.01f, 0.2f), rng.uniform(0.01f, 0.2f), rng.uniform(0.01f, 0.2f)};
      boxes[i] = {c - h, c + h};
      all.extend(boxes[i]);
    }
    for (int a = 0; a < 3; ++a) n.q.start[a] = all.lower[a], n.q.step[a] = framed_step(all.lower[a], all.upper[a]);
    uint8_t* lower[3] = {n.q.q.lower_x, n.q.q.lower_y, n.q.q.lower_z};
    uint8_t* upper[3] = {n.q.q.upper_x, n.q.q.upper_y, n.q.q.upper_z};
    for (int i = 0; i < 8; ++i) {
      n.q.q.child[i] = NodeRef::leaf(uint64_t(i), 1);
      for (int a = 0; a < 3; ++a) {
        lower[a][i] = encode_lower(n.q.start[a], n.q.step[a], boxes[i].lower[a]);
        upper[a][i] = encode_framed_upper(n.q.start[a], n.q.step[a], boxes[i].upper[a]);
      }
      EXPECT_TRUE(decode_child_box(n, i).contains(boxes[i])) << "trial " << trial;
    }
    const RayPrecomp local = rotated_ray(r, n);
    DecodedBoxes<8> decoded;
    const ChildHits<8> h = intersect_children_scalar(n.q, local, r.ray.tfar, decoded);
    for (int i = 0; i < 8; ++i) {
      EXPECT_TRUE(h.mask >> i & 1) << "child " << i << " missed, trial " << trial;
      if (h.mask >> i & 1) { EXPECT_LE(h.entry[i], ts[i]) << "trial " << trial; }
    }
#if defined(__AVX2__)
    DecodedBoxes<8> simd_boxes;
    test::expect_same<8>(intersect_children_simd(n.q, local, r.ray.tfar, simd_boxes), h, trial);
#endif
  }
}

}  // namespace
}  // namespace hb

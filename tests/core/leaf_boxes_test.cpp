// Boxed leaves (core/bvh/leaf_boxes.h): the codes hold every segment with a
// code of margin, the frames traversal derives for a leaf (from an AABB
// parent and from an OBB parent) find the segments a ray passes through, and
// the 8-wide test decides as the scalar one.
#include <gtest/gtest.h>

#include <limits>

#include "core/bvh/build_prim.h"
#include "core/bvh/leaf_boxes.h"
#include "core/bvh/node_writer.h"
#include "tests/test_util.h"

namespace hb {
namespace {

/// Up to 16 segments of random curves (every level), and the frame a parent
/// would give their leaf: the box around their bounds in `frame`.
struct Leaf {
  std::vector<Curve> curves;
  std::vector<SegmentRef> refs;
  OrientedBox frame;
};

Leaf random_leaf(Rng& rng, unsigned n, bool oriented) {
  Leaf l;
  l.frame.frame = oriented ? Frame::from_z(test::random_vec(rng, -1, 1)) : Frame{};
  for (unsigned k = 0; k < n; ++k) {
    l.curves.push_back(test::random_curve(rng));
    const unsigned s = rng.below(kMaxSubdivisionLevel + 1);
    l.refs.push_back(SegmentRef::make(k, s, rng.below(1u << s)));
    l.frame.box.extend(segment_bounds_in(l.curves[k], l.refs[k], l.frame.frame));
  }
  return l;
}

std::vector<uint8_t> codes_of(const Leaf& l) {
  std::vector<uint8_t> q(6 * l.refs.size() + 8, 0);
  encode_leaf_boxes(l.curves, l.refs, l.frame, q.data());
  return q;
}

TEST(LeafBoxes, CodesHoldEveryPointOfTheSegmentWithAMargin) {
  Rng rng(5);
  double width = 0;
  size_t boxes = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const unsigned n = 1 + rng.below(16);
    const Leaf l = random_leaf(rng, n, trial % 3 != 0);
    const std::vector<uint8_t> q = codes_of(l);
    const Vec3f s = unit_scale(l.frame.box);
    for (unsigned k = 0; k < n; ++k) {
      const SegmentRef r = l.refs[k];
      for (int i = 0; i <= 64; ++i) {
        // A point of the segment and its radius, in grid coordinates.
        const Vec4f p = eval(l.curves[r.curve()], r.u0() + (r.u1() - r.u0()) * float(i) / 64.0f);
        const Vec3f local = l.frame.frame.to_local(p.xyz());
        for (int a = 0; a < 3; ++a) {
          const float g = grid_coord((local[a] - l.frame.box.lower[a]) * s[a]);
          const float w = p.w * s[a] * kLeafGridScale;
          const uint8_t lo = q[a * n + k], hi = q[(3 + a) * n + k];
          EXPECT_TRUE(lo == 0 || float(lo) <= g - w - 0.99f) << "trial " << trial << " segment " << k << " axis " << a;
          EXPECT_TRUE(hi == 255 || float(hi) >= g + w + 0.99f) << "trial " << trial << " segment " << k << " axis " << a;
          EXPECT_GE(g - w, -1.0f) << "the frame holds the segment";
          EXPECT_LE(g + w, 254.0f);
        }
      }
      for (int a = 0; a < 3; ++a) width += q[(3 + a) * n + k] - q[a * n + k];
      ++boxes;
    }
  }
  // Boxes of one segment among up to sixteen are well inside their frame's
  // 255 codes: the codes say something.
  EXPECT_LT(width / double(3 * boxes), 160.0);
}

/// Rays through a point of segment k, in world space.
Ray ray_through(Rng& rng, const Leaf& l, unsigned k) {
  const SegmentRef r = l.refs[k];
  const Vec3f p = eval(l.curves[r.curve()], rng.uniform(r.u0(), r.u1())).xyz();
  Ray ray;
  ray.dir = test::random_vec(rng, -1, 1);
  if (rng.below(4) == 0) ray.dir.x = 0.0f;  // in a slab's plane
  ray.org = p - ray.dir * rng.uniform(0.5f, 8.0f);
  return ray;
}

TEST(LeafBoxes, AFramedRayEntersTheBoxOfEverySegmentItPasses) {
  Rng rng(9);
  for (int trial = 0; trial < 3000; ++trial) {
    const bool oriented = trial % 2 == 0;
    const unsigned n = 1 + rng.below(16);
    const Leaf l = random_leaf(rng, n, oriented);
    const std::vector<uint8_t> q = codes_of(l);
    const unsigned k = rng.below(n);
    const RayPrecomp r(ray_through(rng, l, k));
    LeafRay lr;
    if (oriented) {
      // As traversal gets it: the OBB node's test of the leaf's box.
      OBBNode4 node{};
      float m[3][4];
      obb_to_unit_box(l.frame, m);
      for (int row = 0; row < 3; ++row)
        for (int c = 0; c < 4; ++c)
          for (int i = 0; i < 4; ++i) node.m[row][c][i] = m[row][c];
      for (NodeRef& c : node.child) c = NodeRef::leaf(0, n);
      UnitRays4 unit;
      const ChildHits h = intersect_children_simd(node, r, r.ray.tfar, &unit);
      EXPECT_EQ(h.mask, 15) << "trial " << trial << ": the ray passes through the leaf's box";
      to_leaf_rays<true>(unit);
      lr = unit.leaf_ray(2);
    } else {
      lr = leaf_ray(r, l.frame.box);
    }
    const unsigned mask = leaf_box_mask(q.data(), n, lr, r.ray.tnear, r.ray.tfar);
    EXPECT_TRUE(mask >> k & 1) << "trial " << trial << (oriented ? " (OBB frame)" : " (AABB frame)");
    EXPECT_EQ(mask, leaf_box_mask_scalar(q.data(), n, lr, r.ray.tnear, r.ray.tfar));
    // Beyond the segment's box, nothing: a ray that ends before it.
    EXPECT_FALSE(leaf_box_mask(q.data(), n, lr, r.ray.tnear, -1.0f)) << "tfar below tnear";
  }
}

TEST(LeafBoxes, EightWideTestDecidesAsTheScalarOne) {
  Rng rng(13);
  const float inf = std::numeric_limits<float>::infinity();
  size_t taken = 0, total = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const unsigned n = 1 + rng.below(16);
    std::vector<uint8_t> q(6 * n + 8);
    for (unsigned k = 0; k < n; ++k)
      for (int a = 0; a < 3; ++a) {
        uint8_t x = uint8_t(rng.below(256)), y = uint8_t(rng.below(256));
        q[a * n + k] = std::min(x, y), q[(3 + a) * n + k] = std::max(x, y);
      }
    for (unsigned i = 6 * n; i < q.size(); ++i) q[i] = uint8_t(rng.below(256));  // padding: never decides
    LeafRay l;
    for (int a = 0; a < 3; ++a) {
      l.o[a] = rng.uniform(-100.0f, 360.0f);
      const float d = rng.below(8) == 0 ? 0.0f : rng.uniform(-1.0f, 1.0f);
      l.rd[a] = 1.0f / d;  // ±inf for a ray in a slab's plane
      if (rng.below(16) == 0) l.o[a] = float(q[a * n]);  // on a box's face
    }
    const float tfar = rng.below(3) == 0 ? inf : rng.uniform(0.0f, 400.0f);
    const unsigned simd = leaf_box_mask(q.data(), n, l, 0.0f, tfar);
    ASSERT_EQ(simd, leaf_box_mask_scalar(q.data(), n, l, 0.0f, tfar)) << "trial " << trial << ", " << n << " boxes";
    ASSERT_EQ(simd >> n, 0u) << "a lane beyond the leaf";
    taken += unsigned(__builtin_popcount(simd));
    total += n;
  }
  EXPECT_GT(taken, total / 100) << "some boxes are entered";
  EXPECT_LT(taken, total / 2) << "and many are not";
}

}  // namespace
}  // namespace hb

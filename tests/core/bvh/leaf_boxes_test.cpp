// Boxed leaves (core/bvh/leaf_boxes.h), axis aligned and oriented: the codes
// hold every segment with a grid unit of margin, the frames traversal derives
// for a leaf (from an AABB parent and from an OBB parent) find the segments a
// ray passes through, and the 8-wide tests decide as the scalar ones, the
// 16-wide (AVX-512) as the 8-wide.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>

#include "core/bvh/build_prim.h"
#include "core/bvh/leaf_boxes.h"
#include "core/bvh/leaf_boxes16.h"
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

std::vector<uint8_t> codes_of(const Leaf& l, LeafLayout layout = LeafLayout::boxes) {
  std::vector<uint8_t> q(leaf_code_bytes(layout) * l.refs.size() + kLeafCodePadding, 0);
  if (layout == LeafLayout::boxes) encode_leaf_boxes(l.curves, l.refs, l.frame, q.data());
  else if (layout == LeafLayout::axis_obbs) encode_leaf_axis_obbs(l.curves, l.refs, l.frame, q.data());
  else encode_leaf_obbs(l.curves, l.refs, l.frame, q.data());
  return q;
}

/// Grid coordinates of a point of a leaf's frame.
Vec3f grid_of(const Leaf& l, Vec3f world) {
  const Vec3f s = unit_scale(l.frame.box), local = l.frame.frame.to_local(world);
  return {grid_coord((local.x - l.frame.box.lower.x) * s.x), grid_coord((local.y - l.frame.box.lower.y) * s.y),
          grid_coord((local.z - l.frame.box.lower.z) * s.z)};
}

/// f(trial, n, leaf, codes) for 400 random leaves of 1 … 16 segments, two in
/// three in an oriented frame.
template <class F>
void for_random_leaves(uint64_t seed, LeafLayout layout, F f) {
  Rng rng(seed);
  for (int trial = 0; trial < 400; ++trial) {
    const unsigned n = 1 + rng.below(16);
    const Leaf l = random_leaf(rng, n, trial % 3 != 0);
    f(trial, n, l, codes_of(l, layout));
  }
}

/// Segment k's rows as an oriented layout's encoder takes its bounds along
/// them, each row's length in them (a grid unit along it) and what turns a
/// stored bound into their units.
struct OrientedRows {
  Vec3f m[3];
  float unit[3], to_row[3];
};
OrientedRows oriented_rows(LeafLayout layout, const std::vector<uint8_t>& q, unsigned n, unsigned k) {
  OrientedRows o;
  float rot[3][3];
  if (layout == LeafLayout::axis_obbs) detail::axis_obb_integer_rows(q.data(), n, k, rot);
  else detail::decode_obb_rotation(q.data(), n, k, rot);
  for (int r = 0; r < 3; ++r) {
    o.m[r] = {rot[r][0], rot[r][1], rot[r][2]};
    o.unit[r] = layout == LeafLayout::axis_obbs ? length(o.m[r]) : 1.0f;
    o.to_row[r] = layout == LeafLayout::axis_obbs ? detail::kAxisBoundToRow[r] : 1.0f / kObbBoundScale;
  }
  return o;
}

class OrientedCodes : public ::testing::TestWithParam<LeafLayout> {};

TEST_P(OrientedCodes, HoldEveryPointOfTheSegmentWithAMargin) {
  // Along each row of the decoded rotation, the points of the segment's tube
  // (a ball of its radius is an ellipsoid in the grid) lie a grid unit inside
  // the bounds.
  const LeafLayout layout = GetParam();
  double slack = 0;
  size_t rows = 0;
  for_random_leaves(6, layout, [&](int trial, unsigned n, const Leaf& l, const std::vector<uint8_t>& q) {
    const Vec3f gs = unit_scale(l.frame.box) * kLeafGridScale;
    for (unsigned k = 0; k < n; ++k) {
      const SegmentRef r = l.refs[k];
      const OrientedRows o = oriented_rows(layout, q, n, k);
      for (int row = 0; row < 3; ++row) {
        const Vec3f m = o.m[row];
        int16_t lo16, hi16;
        std::memcpy(&lo16, &q[obb_rotation_bytes(layout) * n + 2 * (row * n + k)], 2);
        std::memcpy(&hi16, &q[obb_rotation_bytes(layout) * n + 2 * ((3 + row) * n + k)], 2);
        const float lo = float(lo16) * o.to_row[row], hi = float(hi16) * o.to_row[row];
        const float margin = 0.99f * o.unit[row];
        const float width = std::sqrt(m.x * m.x * gs.x * gs.x + m.y * m.y * gs.y * gs.y + m.z * m.z * gs.z * gs.z);
        for (int i = 0; i <= 64; ++i) {
          const Vec4f p = eval(l.curves[r.curve()], r.u0() + (r.u1() - r.u0()) * float(i) / 64.0f);
          const float x = dot(m, grid_of(l, p.xyz()));
          const float w = p.w * width;
          EXPECT_LE(lo, x - w - margin) << "trial " << trial << " segment " << k << " row " << row;
          EXPECT_GE(hi, x + w + margin) << "trial " << trial << " segment " << k << " row " << row;
        }
        // The definition's extent: the segment's control points (its hull)
        // and its largest radius, along the row; in grid units.
        const Curve sc = segment_curve(l.curves[r.curve()], r);
        float hlo = INFINITY, hhi = -INFINITY;
        for (const Vec4f& p : sc.cp) {
          const float x = dot(m, grid_of(l, p.xyz()));
          hlo = std::min(hlo, x), hhi = std::max(hhi, x);
        }
        slack += ((hi - lo) - (hhi - hlo + 2.0f * max_radius(sc) * width)) / o.unit[row];
        ++rows;
      }
    }
  });
  // Tight besides the margin: the bounds exceed the hull and radius along
  // each row by the two grid units of margin and their rounding, no more.
  EXPECT_LT(slack / double(rows), 2.2);
}

INSTANTIATE_TEST_SUITE_P(LeafBoxes, OrientedCodes, ::testing::Values(LeafLayout::obbs, LeafLayout::axis_obbs),
                         [](const auto& info) { return info.param == LeafLayout::obbs ? "Obbs" : "AxisObbs"; });

TEST(LeafBoxes, AxisCodesAreOnTheOctahedronAndTheirRowsOrthogonal) {
  // Every stored axis has |a| + |b| ≤ 2047 (so c ≥ 0), lies along the
  // segment's chord in the grid within the 12 bits' rounding, and x, y are
  // orthogonal to it and to each other, none of them zero.
  for_random_leaves(8, LeafLayout::axis_obbs, [&](int trial, unsigned n, const Leaf& l, const std::vector<uint8_t>& q) {
    for (unsigned k = 0; k < n; ++k) {
      const OrientedRows o = oriented_rows(LeafLayout::axis_obbs, q, n, k);
      const Vec3f z = o.m[0], x = o.m[1], y = o.m[2];
      EXPECT_GE(z.z, 0.0f) << "trial " << trial;
      EXPECT_EQ(std::fabs(z.x) + std::fabs(z.y) + z.z, float(kAxisScale)) << "trial " << trial;
      // (Exactly: integers, their products summed in double.)
      auto dot_exact = [](Vec3f u, Vec3f v) {
        return double(u.x) * double(v.x) + double(u.y) * double(v.y) + double(u.z) * double(v.z);
      };
      EXPECT_EQ(dot_exact(z, x), 0.0) << "trial " << trial;
      EXPECT_EQ(dot_exact(z, y), 0.0) << "trial " << trial;
      EXPECT_EQ(dot_exact(x, y), 0.0) << "trial " << trial;
      EXPECT_GT(length(x), 0.0f) << "trial " << trial;
      EXPECT_GT(length(y), 0.0f) << "trial " << trial;
      const Curve sc = segment_curve(l.curves[l.refs[k].curve()], l.refs[k]);
      const Vec3f chord = grid_of(l, sc.cp[3].xyz()) - grid_of(l, sc.cp[0].xyz());
      if (length(chord) > 1.0f) {
        EXPECT_GT(std::fabs(dot(normalize(chord), z / length(z))), 0.9995f) << "trial " << trial << " segment " << k;
      }
    }
  });
}

TEST(LeafBoxes, CodesHoldEveryPointOfTheSegmentWithAMargin) {
  double width = 0;
  size_t boxes = 0;
  for_random_leaves(5, LeafLayout::boxes, [&](int trial, unsigned n, const Leaf& l, const std::vector<uint8_t>& q) {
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
  });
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
  size_t entered = 0, entered_oriented = 0, entered_axis = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const bool oriented = trial % 2 == 0;
    const unsigned n = 1 + rng.below(16);
    const Leaf l = random_leaf(rng, n, oriented);
    const std::vector<uint8_t> q = codes_of(l);
    const unsigned k = rng.below(n);
    const RayPrecomp r(ray_through(rng, l, k));
    LeafRay lr, lro;  // the frames of axis-aligned and of oriented segment boxes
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
      const ChildHits<4> h = intersect_children_simd(node, r, r.ray.tfar, &unit);
      EXPECT_EQ(h.mask, 15) << "trial " << trial << ": the ray passes through the leaf's box";
      UnitRays4 unit_o = unit;
      to_leaf_rays<true, LeafLayout::boxes>(unit);
      to_leaf_rays<true, LeafLayout::obbs>(unit_o);
      lr = leaf_ray<LeafLayout::boxes>(unit, 2);
      lro = leaf_ray<LeafLayout::obbs>(unit_o, 2);
    } else {
      lr = leaf_ray<LeafLayout::boxes>(r, l.frame.box);
      lro = leaf_ray<LeafLayout::obbs>(r, l.frame.box);
    }
    const unsigned mask = leaf_box_mask(q.data(), n, lr, r.ray.tnear, r.ray.tfar);
    EXPECT_TRUE(mask >> k & 1) << "trial " << trial << (oriented ? " (OBB frame)" : " (AABB frame)");
    EXPECT_EQ(mask, leaf_box_mask_scalar(q.data(), n, lr, r.ray.tnear, r.ray.tfar));
    // Beyond the segment's box, nothing: a ray that ends before it.
    EXPECT_FALSE(leaf_box_mask(q.data(), n, lr, r.ray.tnear, -1.0f)) << "tfar below tnear";
    // The same for the oriented boxes, which cull more, of either coding.
    const std::vector<uint8_t> qo = codes_of(l, LeafLayout::obbs);
    const unsigned omask = leaf_obb_mask(qo.data(), n, lro, r.ray.tnear, r.ray.tfar);
    EXPECT_TRUE(omask >> k & 1) << "trial " << trial << (oriented ? " (OBB frame)" : " (AABB frame), oriented boxes");
    EXPECT_EQ(omask, leaf_obb_mask_scalar(qo.data(), n, lro, r.ray.tnear, r.ray.tfar));
    const std::vector<uint8_t> qa = codes_of(l, LeafLayout::axis_obbs);
    const unsigned amask = leaf_obb_mask<LeafLayout::axis_obbs>(qa.data(), n, lro, r.ray.tnear, r.ray.tfar);
    EXPECT_TRUE(amask >> k & 1) << "trial " << trial << (oriented ? " (OBB frame)" : " (AABB frame), axis-coded boxes");
    EXPECT_EQ(amask, leaf_obb_mask_scalar<LeafLayout::axis_obbs>(qa.data(), n, lro, r.ray.tnear, r.ray.tfar));
    entered += unsigned(__builtin_popcount(mask)), entered_oriented += unsigned(__builtin_popcount(omask));
    entered_axis += unsigned(__builtin_popcount(amask));
  }
  EXPECT_LT(entered_oriented, entered) << "oriented boxes are the tighter";
  EXPECT_LT(entered_axis, entered) << "axis-coded oriented boxes too";
}

TEST(LeafBoxes, LeafRaysOfAxisAlignedFramesAreTheScalarOnesBitForBit) {
  Rng rng(17);
  auto bits = [](const LeafRay& l) {
    std::array<uint32_t, 6> b;
    std::memcpy(b.data(), &l, sizeof l);
    return b;
  };
  for (int trial = 0; trial < 20000; ++trial) {
    // Boxes of every size and place, flat ones (an extent below the floor) and
    // points among them; rays in a slab's plane (inverse direction ±inf).
    const float scale = std::ldexp(1.0f, int(rng.below(40)) - 20);
    Box3f b;
    b.extend(test::random_vec(rng, -scale, scale));
    if (rng.below(8) != 0) b.extend(test::random_vec(rng, -scale, scale));
    if (rng.below(4) == 0) b.upper.y = b.lower.y;
    Ray ray{test::random_vec(rng, -4 * scale, 4 * scale), test::random_vec(rng, -1, 1)};
    if (rng.below(4) == 0) ray.dir.x = 0.0f;
    const RayPrecomp r(ray);
    EXPECT_EQ(bits(leaf_ray<LeafLayout::boxes>(r, b)), bits(leaf_ray_scalar<LeafLayout::boxes>(r, b)))
        << "trial " << trial;
    EXPECT_EQ(bits(leaf_ray<LeafLayout::obbs>(r, b)), bits(leaf_ray_scalar<LeafLayout::obbs>(r, b)))
        << "trial " << trial;
    // The same box as a quantized node's decoded child box, lane 5 of 8.
    DecodedBoxes<8> lanes{};
    for (int a = 0; a < 3; ++a) lanes.b[a][5] = b.lower[a], lanes.b[3 + a][5] = b.upper[a];
    EXPECT_EQ(bits(leaf_ray<LeafLayout::obbs>(r, lanes, 5)), bits(leaf_ray_scalar<LeafLayout::obbs>(r, b)))
        << "trial " << trial;
    EXPECT_EQ(bits(leaf_ray<LeafLayout::boxes>(r, lanes, 5)), bits(leaf_ray_scalar<LeafLayout::boxes>(r, b)))
        << "trial " << trial;
  }
}

/// One random case of the SIMD leaf tests: n ≤ 16 boxes of each kind from
/// random codes and a ray (as LeafRay for axis-aligned boxes, the inverse
/// direction, and for oriented ones, the direction), with padding past the
/// codes that never decides.
struct CodesCase {
  unsigned n;
  std::vector<uint8_t> q, qo;  // axis-aligned codes; oriented ones (read also as axis-coded)
  LeafRay l, lo;
  float tfar;
};

CodesCase random_codes(Rng& rng) {
  const float inf = std::numeric_limits<float>::infinity();
  CodesCase c;
  const unsigned n = c.n = 1 + rng.below(16);
  c.q.resize(6 * n + 8);
  for (unsigned k = 0; k < n; ++k)
    for (int a = 0; a < 3; ++a) {
      uint8_t x = uint8_t(rng.below(256)), y = uint8_t(rng.below(256));
      c.q[a * n + k] = std::min(x, y), c.q[(3 + a) * n + k] = std::max(x, y);
    }
  for (unsigned i = 6 * n; i < c.q.size(); ++i) c.q[i] = uint8_t(rng.below(256));  // padding: never decides
  for (int a = 0; a < 3; ++a) {
    c.l.o[a] = rng.uniform(-100.0f, 360.0f);
    const float d = rng.below(8) == 0 ? 0.0f : rng.uniform(-1.0f, 1.0f);
    c.l.d[a] = 1.0f / d;  // ±inf for a ray in a slab's plane
    c.lo.d[a] = d;
    if (rng.below(16) == 0) c.l.o[a] = float(c.q[a * n]);  // on a box's face
    c.lo.o[a] = c.l.o[a];
  }
  c.tfar = rng.below(3) == 0 ? inf : rng.uniform(0.0f, 400.0f);
  // Oriented boxes from random codes: any rotation, bounds around the grid.
  c.qo.resize(leaf_code_bytes(LeafLayout::obbs) * n + kLeafCodePadding);
  for (auto& x : c.qo) x = uint8_t(rng.below(256));
  for (unsigned k = 0; k < n; ++k)
    for (int row = 0; row < 3; ++row) {
      int16_t a = int16_t(rng.uniform(-100, 400) * kObbBoundScale), b = int16_t(rng.uniform(-100, 400) * kObbBoundScale);
      const int16_t lo = std::min(a, b), hi = std::max(a, b);
      std::memcpy(&c.qo[kObbRotationBytes * n + 2 * (row * n + k)], &lo, 2);
      std::memcpy(&c.qo[kObbRotationBytes * n + 2 * ((3 + row) * n + k)], &hi, 2);
    }
  return c;
}

TEST(LeafBoxes, EightWideTestsDecideAsTheScalarOnes) {
  Rng rng(13);
  size_t taken = 0, taken_axis = 0, total = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const CodesCase c = random_codes(rng);
    const unsigned n = c.n;
    const float tfar = c.tfar;
    // And where the ray enters each box that it enters, bit for bit (traversal
    // tests a leaf's segments nearest first by these).
    float e_simd[16], e_scalar[16];
    auto same_entries = [&](unsigned mask) {
      for (unsigned k = 0; k < n; ++k)
        if (mask >> k & 1 && std::memcmp(&e_simd[k], &e_scalar[k], sizeof(float)) != 0) return false;
      return true;
    };
    const unsigned osimd = leaf_obb_mask(c.qo.data(), n, c.lo, 0.0f, tfar, e_simd);
    ASSERT_EQ(osimd, leaf_obb_mask_scalar(c.qo.data(), n, c.lo, 0.0f, tfar, e_scalar))
        << "trial " << trial << ", " << n << " oriented boxes";
    ASSERT_TRUE(same_entries(osimd)) << "trial " << trial << ", " << n << " oriented boxes";
    ASSERT_EQ(osimd, leaf_obb_mask(c.qo.data(), n, c.lo, 0.0f, tfar)) << "the entries change nothing";
    // The same codes read as axis-coded boxes (3 bytes of axis, then bounds):
    // any axis, on the octahedron or not, decides alike in both tests.
    const unsigned asimd = leaf_obb_mask<LeafLayout::axis_obbs>(c.qo.data(), n, c.lo, 0.0f, tfar, e_simd);
    ASSERT_EQ(asimd, leaf_obb_mask_scalar<LeafLayout::axis_obbs>(c.qo.data(), n, c.lo, 0.0f, tfar, e_scalar))
        << "trial " << trial << ", " << n << " axis-coded boxes";
    ASSERT_TRUE(same_entries(asimd)) << "trial " << trial << ", " << n << " axis-coded boxes";
    taken_axis += unsigned(__builtin_popcount(asimd));
    const unsigned simd = leaf_box_mask(c.q.data(), n, c.l, 0.0f, tfar, e_simd);
    ASSERT_EQ(simd, leaf_box_mask_scalar(c.q.data(), n, c.l, 0.0f, tfar, e_scalar))
        << "trial " << trial << ", " << n << " boxes";
    ASSERT_TRUE(same_entries(simd)) << "trial " << trial << ", " << n << " boxes";
    ASSERT_EQ(simd >> n, 0u) << "a lane beyond the leaf";
    taken += unsigned(__builtin_popcount(simd));
    total += n;
  }
  EXPECT_GT(taken, total / 100) << "some boxes are entered";
  EXPECT_GT(taken_axis, 0u) << "some axis-coded boxes are entered";
  EXPECT_LT(taken, total / 2) << "and many are not";
}

// The 16-lane tests against the eight-lane ones: the same mask and every
// entry of the leaf's segments the same bits, whether entered or not. Each
// case's codes are copied to a buffer that ends where they do, so that
// AddressSanitizer (the asan preset) reports any read past them.
TEST(LeafBoxes, SixteenLaneTestsDecideAsTheEightLaneOnes) {
  if (!have_leaf_tests16()) GTEST_SKIP() << "this CPU or build has no AVX-512 leaf tests";
  Rng rng(17);
  size_t taken = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const CodesCase c = random_codes(rng);
    const unsigned n = c.n;
    alignas(64) float e8[16], e16[16];
    auto check = [&]<LeafLayout L>(const std::vector<uint8_t>& codes, const LeafRay& ray, const char* what) {
      const std::vector<uint8_t> exact(codes.begin(), codes.begin() + leaf_code_bytes(L) * n);
      const unsigned m8 = leaf_mask<L, true>(codes.data(), n, ray, 0.0f, c.tfar, e8);
      const unsigned m16 = leaf_mask16<L>(exact.data(), n, ray, 0.0f, c.tfar, e16);
      EXPECT_EQ(m16, m8) << "trial " << trial << ", " << n << " " << what;
      EXPECT_EQ(std::memcmp(e8, e16, n * sizeof(float)), 0) << "trial " << trial << ", " << n << " " << what;
      taken += unsigned(__builtin_popcount(m16));
    };
    check.template operator()<LeafLayout::boxes>(c.q, c.l, "boxes");
    check.template operator()<LeafLayout::obbs>(c.qo, c.lo, "oriented boxes");
    check.template operator()<LeafLayout::axis_obbs>(c.qo, c.lo, "axis-coded boxes");
    if (HasFailure()) break;
  }
  EXPECT_GT(taken, 1000u) << "some boxes are entered";
}

}  // namespace
}  // namespace hb

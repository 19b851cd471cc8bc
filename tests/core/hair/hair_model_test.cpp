// Catmull-Rom conversion of strands to Bézier curves: interpolation, C1
// continuity and curve numbering, on seeded random strands.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "core/hair/hair_model.h"
#include "core/math/random.h"

namespace hb {
namespace {

/// A model of random strands (0–12 points each, so empty, single-point and
/// two-point strands occur), radii in [0.01, 0.1].
HairModel random_model(uint64_t seed, unsigned strands) {
  Rng rng(seed);
  HairModel m;
  std::vector<Vec4f> pts;
  for (unsigned k = 0; k < strands; ++k) {
    pts.resize(rng.below(13));
    for (Vec4f& p : pts)
      p = Vec4f(rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(0.01f, 0.1f));
    m.add_strand(pts.data(), pts.size());
  }
  return m;
}

std::string describe(const HairModel& m, size_t k) {
  std::ostringstream s;
  s << "strand " << k << ":";
  for (uint32_t i = m.strand_begin[k]; i < m.strand_begin[k + 1]; ++i)
    s << " (" << m.points[i].x << ", " << m.points[i].y << ", " << m.points[i].z << ", r " << m.points[i].w
      << ")";
  return s.str();
}

TEST(CatmullRom, PassesThroughThePoints) {
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    HairModel m = random_model(seed, 50);
    std::vector<Curve> curves = catmull_rom_curves(m);
    size_t c = 0;
    for (size_t k = 0; k < m.strand_count(); ++k) {
      const Vec4f* p = m.points.data() + m.strand_begin[k];
      for (size_t i = 0; i + 1 < m.strand_size(k); ++i, ++c) {
        ASSERT_LT(c, curves.size()) << "seed " << seed << " " << describe(m, k);
        EXPECT_EQ(curves[c].cp[0], p[i]) << "seed " << seed << " curve " << i << " of " << describe(m, k);
        EXPECT_EQ(curves[c].cp[3], p[i + 1]) << "seed " << seed << " curve " << i << " of " << describe(m, k);
      }
    }
    EXPECT_EQ(c, curves.size()) << "seed " << seed;
  }
}

TEST(CatmullRom, IsC1AcrossCurves) {
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    HairModel m = random_model(seed, 50);
    std::vector<Curve> curves = catmull_rom_curves(m);
    size_t c = 0;
    for (size_t k = 0; k < m.strand_count(); ++k) {
      const size_t n = m.strand_size(k) >= 2 ? m.strand_size(k) - 1 : 0;
      for (size_t i = 0; i + 1 < n; ++i) {
        const Vec4f end = eval_derivative(curves[c + i], 1.0f);
        const Vec4f start = eval_derivative(curves[c + i + 1], 0.0f);
        const Vec4f diff = end - start;
        const float scale =
            1.0f + std::max({std::abs(end.x), std::abs(end.y), std::abs(end.z), std::abs(end.w)});
        const float err = std::max({std::abs(diff.x), std::abs(diff.y), std::abs(diff.z), std::abs(diff.w)});
        EXPECT_LE(err, 1e-5f * scale)
            << "seed " << seed << " joint after curve " << i << " of " << describe(m, k)
            << "\n  end derivative (" << end.x << ", " << end.y << ", " << end.z << ") start derivative ("
            << start.x << ", " << start.y << ", " << start.z << ")";
      }
      c += n;
    }
  }
}

TEST(CatmullRom, CurveCountIsPointsMinusOnePerStrand) {
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    HairModel m = random_model(seed, 40);
    size_t expected = 0;
    for (size_t k = 0; k < m.strand_count(); ++k)
      expected += m.strand_size(k) >= 1 ? m.strand_size(k) - 1 : 0;
    EXPECT_EQ(m.curve_count(), expected) << "seed " << seed;
    EXPECT_EQ(catmull_rom_curves(m).size(), expected) << "seed " << seed;
  }
}

TEST(CatmullRom, StraightStrandGivesStraightCurves) {
  // Evenly spaced points on a line: every curve is straight (d_max 0), and
  // the inner ones, away from the repeated end points, are uniformly
  // parametrised, so their midpoint is the mean of their ends.
  HairModel m;
  std::vector<Vec4f> pts;
  for (int i = 0; i < 8; ++i) pts.push_back(Vec4f(Vec3f{1, 2, 3} * float(i), 0.05f));
  m.add_strand(pts.data(), pts.size());
  std::vector<Curve> curves = catmull_rom_curves(m);
  ASSERT_EQ(curves.size(), 7u);
  for (const Curve& c : curves) EXPECT_LE(curvature_dmax(c), 1e-5f);
  for (size_t i = 1; i + 1 < curves.size(); ++i) {
    const Curve& c = curves[i];
    Vec4f mid = eval(c, 0.5f), expect = (c.cp[0] + c.cp[3]) * 0.5f;
    EXPECT_NEAR(mid.x, expect.x, 1e-5f);
    EXPECT_NEAR(mid.y, expect.y, 1e-5f);
    EXPECT_NEAR(mid.z, expect.z, 1e-5f);
  }
}

}  // namespace
}  // namespace hb

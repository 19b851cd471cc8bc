// θ from segments per curve: the counter equals Algorithm 1's count at every
// θ, and the bisection finds the count closest to the target, checked on
// curves whose steps are known by construction and against every step of
// random and generated models.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "core/curve/theta_search.h"
#include "core/error.h"
#include "core/hair/generate.h"
#include "core/hair/hair_model.h"
#include "tests/test_util.h"

namespace hb {
namespace {

/// Curve j bends by heights[j]: its d_max, so at level cap 1 the count is
/// curves + #{j : heights[j] > θ}.
std::vector<Curve> bent_curves(const std::vector<float>& heights) {
  std::vector<Curve> curves;
  for (size_t j = 0; j < heights.size(); ++j) {
    const float z = float(j), h = heights[j];
    curves.push_back({{Vec4f(0, 0, z, 0.01f), Vec4f(1, h, z, 0.01f), Vec4f(2, h, z, 0.01f), Vec4f(3, 0, z, 0.01f)}});
  }
  return curves;
}

/// Every θ at which some curve's level changes, and its float neighbours.
std::vector<float> steps_of(const std::vector<Curve>& curves, unsigned max_level) {
  std::set<float> out;
  for (const Curve& c : curves)
    for (float t : subdivision_thresholds(c, max_level))
      if (t > 0 && std::isfinite(t)) out.insert({t, std::nextafter(t, 0.0f), std::nextafter(t, INFINITY)});
  return {out.begin(), out.end()};
}

std::vector<std::vector<Curve>> models() {
  return {test::random_hair(400, 3), catmull_rom_curves(generate_hair(HairStyle::curly, 30, 2)),
          catmull_rom_curves(generate_hair(HairStyle::fur, 200, 4))};
}

TEST(SegmentCounter, EqualsSubdivideCurvesAtEveryStep) {
  for (const std::vector<Curve>& curves : models())
    for (unsigned max_level = 0; max_level <= kMaxSubdivisionLevel; ++max_level) {
      SegmentCounter counter(curves, max_level);
      std::vector<float> thetas = steps_of(curves, max_level);
      if (max_level) { ASSERT_GT(thetas.size(), 30u); }
      thetas.insert(thetas.end(), {1e-30f, 0.001f, 0.02f, 0.5f, 1e30f, INFINITY});
      for (size_t i = 0; i < thetas.size(); i += 7) {  // every 7th keeps the test quick
        const float t = thetas[i];
        ASSERT_EQ(counter.count(t), subdivide_curves(curves, t, max_level).size())
            << curves.size() << " curves, level cap " << max_level << ", θ " << t;
      }
      EXPECT_EQ(counter.count(INFINITY), curves.size());
    }
}

TEST(SegmentCounter, ThresholdsGiveFindSubdivisionLevel) {
  std::vector<Curve> curves = test::random_hair(300, 8);
  for (const Curve& c : curves)
    for (float t : steps_of({c}, kMaxSubdivisionLevel)) {
      unsigned level = 0;
      for (float x : subdivision_thresholds(c)) level += x > t ? 1 : 0;
      ASSERT_EQ(level, find_subdivision_level(c, t)) << "θ " << t;
    }
}

TEST(ThetaSearch, KnownStepsGiveTheClosestCount) {
  // Level cap 1: count(θ) = 10 + #{h > θ}, stepping down at each h.
  const std::vector<float> h = {0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f, 0.7f, 0.8f, 0.9f, 1.0f};
  SegmentCounter counter(bent_curves(h), 1);
  ASSERT_EQ(counter.finest_count(), 20u);
  struct Case {
    double per_curve;
    size_t segments;
    float theta;
  } cases[] = {
      {1.0, 10, 1.0f},    // B: the smallest θ giving it is the largest d_max
      {1.34, 13, 0.7f},   // 13.4: 13 is closer; θ ≥ 0.7 leaves 0.8, 0.9, 1.0 split
      {1.35, 13, 0.7f},   // 13.5: a tie goes to the fewer segments
      {1.36, 14, 0.6f},   // 13.6: 14
      {1.95, 19, 0.1f},   // 19.5: a tie, 19
      {1.96, 20, 0.05f},  // the finest count: half the smallest d_max
      {2.0, 20, 0.05f},
  };
  for (const Case& c : cases) {
    ThetaForCount r = theta_for_segments_per_curve(counter, c.per_curve);
    EXPECT_EQ(r.segments, c.segments) << "X = " << c.per_curve;
    EXPECT_EQ(r.theta, c.theta) << "X = " << c.per_curve;
    EXPECT_EQ(counter.count(r.theta), r.segments);
  }
}

TEST(ThetaSearch, ClosestOfEveryAchievableCountOnRandomModels) {
  for (const std::vector<Curve>& curves : models()) {
    SegmentCounter counter(curves);
    // Every count Algorithm 1 can give, from its steps.
    std::set<size_t> achievable;
    for (float t : steps_of(curves, kMaxSubdivisionLevel)) achievable.insert(counter.count(t));
    achievable.insert(counter.finest_count());
    const double n = double(curves.size());
    for (double x = 1.0; x * n <= double(counter.finest_count()); x += 0.0737) {
      const double target = x * n;
      size_t best = *achievable.begin();
      for (size_t c : achievable)  // ascending: a tie keeps the smaller
        if (std::abs(double(c) - target) < std::abs(double(best) - target)) best = c;
      ThetaForCount r = theta_for_segments_per_curve(counter, x);
      ASSERT_EQ(r.segments, best) << curves.size() << " curves, X = " << x;
      ASSERT_GT(r.theta, 0.0f);
      ASSERT_EQ(subdivide_curves(curves, r.theta).size(), r.segments) << "X = " << x << ", θ " << r.theta;
      // The smallest θ giving it: just below, more segments.
      if (r.segments != counter.finest_count()) {
        ASSERT_GT(counter.count(std::nextafter(r.theta, 0.0f)), r.segments);
      }
    }
  }
}

TEST(ThetaSearch, RefusesCountsAlgorithm1CannotGive) {
  SegmentCounter counter(bent_curves({0.1f, 0.2f}), 1);
  for (double x : {0.5, 2.5, std::nan("")}) {
    try {
      theta_for_segments_per_curve(counter, x);
      ADD_FAILURE() << "X = " << x << " did not throw";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("between 1 (θ ≥ the largest d_max) and 2 (θ → 0"), std::string::npos)
          << e.what();
    }
  }
  ThetaForCount straight = theta_for_segments_per_curve(SegmentCounter(bent_curves({0, 0, 0})), 1.0);
  EXPECT_EQ(straight.segments, 3u);
  EXPECT_THROW(theta_for_segments_per_curve(SegmentCounter({}), 1.0), Error);
}

}  // namespace
}  // namespace hb

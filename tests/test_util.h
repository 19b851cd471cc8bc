// Shared test inputs: seeded random curves and small models, and the
// comparison of two hit lists that prints the first rays that differ.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "core/bvh/traverse/counters.h"
#include "core/curve/bezier.h"
#include "core/math/random.h"
#include "core/ray/ray.h"

namespace hb::test {

inline Vec3f random_vec(Rng& rng, float lo, float hi) {
  return {rng.uniform(lo, hi), rng.uniform(lo, hi), rng.uniform(lo, hi)};
}

/// A random curve in [-1, 1]^3 with radii in [0.001, 0.05].
inline Curve random_curve(Rng& rng) {
  Curve c;
  for (Vec4f& p : c.cp) p = Vec4f(random_vec(rng, -1, 1), rng.uniform(0.001f, 0.05f));
  return c;
}

/// `n` random short, bent curves scattered in a box of side `extent`: a stand-in
/// for hair with every orientation.
inline std::vector<Curve> random_hair(unsigned n, uint64_t seed, float extent = 4.0f, float length = 0.4f) {
  Rng rng(seed);
  std::vector<Curve> curves(n);
  for (Curve& c : curves) {
    Vec3f p = random_vec(rng, -extent / 2, extent / 2);
    Vec3f d = normalize(random_vec(rng, -1, 1)) * (length / 3);
    float r = rng.uniform(0.005f, 0.02f);
    for (int k = 0; k < 4; ++k) {
      c.cp[k] = Vec4f(p, r * (1.0f - 0.2f * float(k)));
      p = p + d + random_vec(rng, -length / 4, length / 4);
    }
  }
  return curves;
}

/// Rays from random points on a sphere around the scene towards random
/// points inside it, plus rays starting inside (secondary-ray-like).
inline std::vector<Ray> random_rays(unsigned n, uint64_t seed, float extent = 4.0f) {
  Rng rng(seed);
  std::vector<Ray> rays(n);
  for (unsigned i = 0; i < n; ++i) {
    Ray& r = rays[i];
    Vec3f target = random_vec(rng, -extent / 2, extent / 2);
    if (i % 2) {
      r.org = target;
      r.dir = normalize(random_vec(rng, -1, 1));
      r.tnear = 0.01f;
    } else {
      r.org = normalize(random_vec(rng, -1, 1)) * (extent * 2);
      r.dir = normalize(target - r.org);
    }
  }
  return rays;
}

/// Same curve index and t within `rel` relative for every ray; prints the
/// first few rays that differ.
inline ::testing::AssertionResult same_hits(const std::vector<Ray>& rays, const std::vector<Hit>& expected,
                                            const std::vector<Hit>& actual, float rel = 1e-6f) {
  std::ostringstream msg;
  size_t bad = 0;
  for (size_t i = 0; i < rays.size(); ++i) {
    const Hit &e = expected[i], &a = actual[i];
    bool ok = e.curve == a.curve && (!e.valid() || std::abs(e.t - a.t) <= rel * std::abs(e.t));
    if (ok) continue;
    if (bad++ < 5) {
      const Ray& r = rays[i];
      msg << "ray " << i << " org (" << r.org.x << ", " << r.org.y << ", " << r.org.z << ") dir (" << r.dir.x
          << ", " << r.dir.y << ", " << r.dir.z << ") tnear " << r.tnear << ": expected curve " << e.curve
          << " t " << e.t << ", got curve " << a.curve << " t " << a.t << "\n";
    }
  }
  if (bad == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << bad << " of " << rays.size() << " rays differ:\n" << msg.str();
}

/// Every counter's value in TraversalCounters::for_each's order, so that two
/// traversals' counters compare (and print) as one vector.
inline std::vector<uint64_t> counter_values(const TraversalCounters& c) {
  std::vector<uint64_t> v;
  c.for_each([&](const char*, uint64_t n) { v.push_back(n); });
  return v;
}

}  // namespace hb::test

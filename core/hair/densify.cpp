#include "core/hair/densify.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/math/random.h"

namespace hb {
namespace {

/// Mean distance from each root to its nearest distinct root (0 if there is
/// none). A uniform grid with cells about one expected spacing wide, sized for
/// roots on a surface (G roots on an area ~ extent²), keeps this near-linear.
float mean_nearest_root_distance(const std::vector<Vec3f>& roots) {
  const size_t n = roots.size();
  if (n < 2) return 0.0f;
  Box3f box;
  for (Vec3f p : roots) box.extend(p);
  const float extent = max_component(box.extent());
  if (!(extent > 0.0f)) return 0.0f;
  const float h = extent / std::max(1.0f, std::ceil(std::sqrt(float(n))));
  int dims[3];
  for (int a = 0; a < 3; ++a) dims[a] = std::max(1, int(std::ceil(box.extent()[a] / h)));
  auto cell_of = [&](Vec3f p, int a) {
    return std::clamp(int((p[a] - box.lower[a]) / h), 0, dims[a] - 1);
  };
  auto key = [&](int x, int y, int z) { return (uint64_t(z) * dims[1] + y) * dims[0] + x; };

  // Roots sorted by cell; a cell's roots are found by binary search.
  std::vector<std::pair<uint64_t, uint32_t>> order(n);
  for (size_t i = 0; i < n; ++i)
    order[i] = {key(cell_of(roots[i], 0), cell_of(roots[i], 1), cell_of(roots[i], 2)), uint32_t(i)};
  std::sort(order.begin(), order.end());

  double sum = 0.0;
  size_t counted = 0;
  const int max_ring = std::max(dims[0], std::max(dims[1], dims[2]));
  for (size_t i = 0; i < n; ++i) {
    const Vec3f p = roots[i];
    const int c[3] = {cell_of(p, 0), cell_of(p, 1), cell_of(p, 2)};
    float best2 = std::numeric_limits<float>::infinity();
    for (int r = 0; r <= max_ring; ++r) {
      // Visit the shell of cells at Chebyshev distance r.
      for (int z = c[2] - r; z <= c[2] + r; ++z) {
        if (z < 0 || z >= dims[2]) continue;
        for (int y = c[1] - r; y <= c[1] + r; ++y) {
          if (y < 0 || y >= dims[1]) continue;
          for (int x = c[0] - r; x <= c[0] + r; ++x) {
            if (x < 0 || x >= dims[0]) continue;
            if (std::max({std::abs(x - c[0]), std::abs(y - c[1]), std::abs(z - c[2])}) != r) continue;
            const uint64_t k = key(x, y, z);
            auto it = std::lower_bound(order.begin(), order.end(), std::pair<uint64_t, uint32_t>{k, 0});
            for (; it != order.end() && it->first == k; ++it) {
              const Vec3f d = roots[it->second] - p;
              const float d2 = dot(d, d);
              if (d2 > 0.0f) best2 = std::min(best2, d2);
            }
          }
        }
      }
      // Unvisited cells are at least r·h away from p.
      if (best2 <= (float(r) * h) * (float(r) * h)) break;
    }
    if (std::isfinite(best2)) {
      sum += std::sqrt(double(best2));
      ++counted;
    }
  }
  return counted ? float(sum / double(counted)) : 0.0f;
}

/// Direction the strand leaves its root: towards the first point not at the root.
Vec3f root_tangent(const Vec4f* p, size_t n) {
  for (size_t i = 1; i < n; ++i) {
    Vec3f d = p[i].xyz() - p[0].xyz();
    if (dot(d, d) > 0.0f) return d;
  }
  return {0, 1, 0};
}

}  // namespace

HairModel densify(const HairModel& guides, const DensifyOptions& o) {
  if (!(std::isfinite(o.root_radius) && o.root_radius >= 0.0f))
    throw Error("densify: root_radius " + std::to_string(o.root_radius) + " must be finite and ≥ 0");
  if (!(std::isfinite(o.tip_spread) && o.tip_spread >= 0.0f))
    throw Error("densify: tip_spread " + std::to_string(o.tip_spread) + " must be finite and ≥ 0");
  const size_t guides_n = guides.strand_count();
  const uint64_t total_points = uint64_t(guides.points.size()) * (uint64_t(o.per_guide) + 1);
  if (total_points > 0xffffffffull)
    throw Error("densify: " + std::to_string(guides.points.size()) + " guide points × " +
                std::to_string(o.per_guide + 1ull) + " exceed the model's 2^32 − 1 points");

  float radius = o.root_radius;
  if (radius == 0.0f) {
    std::vector<Vec3f> roots;
    roots.reserve(guides_n);
    for (size_t g = 0; g < guides_n; ++g)
      if (guides.strand_size(g) > 0) roots.push_back(guides.points[guides.strand_begin[g]].xyz());
    radius = 0.5f * mean_nearest_root_distance(roots);
    if (!(radius > 0.0f)) {
      const Box3f b = guides.bounds();
      radius = b.empty() ? 0.0f : 0.01f * length(b.extent());
    }
  }
  const float jitter = 0.02f * radius;

  HairModel out = guides;
  out.points.reserve(total_points);
  out.strand_begin.reserve(guides_n * (size_t(o.per_guide) + 1) + 1);
  std::vector<Vec4f> follower;
  for (size_t g = 0; g < guides_n; ++g) {
    const Vec4f* p = guides.points.data() + guides.strand_begin[g];
    const size_t n = guides.strand_size(g);
    // One stream per guide: a guide's followers do not depend on the others.
    Rng rng(o.seed, g);
    const Frame f = Frame::from_z(n > 0 ? root_tangent(p, n) : Vec3f{0, 1, 0});
    for (unsigned j = 0; j < o.per_guide; ++j) {
      // Uniform in the disc perpendicular to the root tangent.
      const float r = radius * std::sqrt(rng.uniform());
      const float phi = 2.0f * std::numbers::pi_v<float> * rng.uniform();
      const Vec3f offset = f.vx * (r * std::cos(phi)) + f.vy * (r * std::sin(phi));
      follower.resize(n);
      for (size_t i = 0; i < n; ++i) {
        const float s = n > 1 ? float(i) / float(n - 1) : 0.0f;
        const float scale = 1.0f + (o.tip_spread - 1.0f) * s;
        Vec3f q = p[i].xyz() + offset * scale;
        if (i > 0) {
          // Drawn one by one, z first: the order of a call's arguments is
          // unspecified (clang's is not GCC's), and this is the order GCC drew
          // them in when the published models were made.
          const float dz = rng.uniform(-1, 1), dy = rng.uniform(-1, 1), dx = rng.uniform(-1, 1);
          q = q + Vec3f(dx, dy, dz) * jitter;
        }
        follower[i] = Vec4f(q, p[i].w);
      }
      out.add_strand(follower.data(), n);
    }
  }
  return out;
}

}  // namespace hb

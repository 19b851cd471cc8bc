#include "core/intersect/brute_force.h"

#include <tbb/parallel_for.h>

#include "core/intersect/line_pieces.h"

namespace hb {

Hit brute_force_hit(const std::vector<Curve>& curves, const Ray& ray, unsigned L) {
  Hit hit;
  RayPrecomp r(ray);
  if (!r.valid()) return hit;
  for (size_t i = 0; i < curves.size(); ++i) intersect_curve(r, curves[i], uint32_t(i), L, hit);
  return hit;
}

void brute_force_trace(const std::vector<Curve>& curves, std::span<const Ray> rays, std::span<Hit> hits,
                       unsigned L) {
  tbb::parallel_for(size_t(0), rays.size(), [&](size_t i) { hits[i] = brute_force_hit(curves, rays[i], L); });
}

}  // namespace hb

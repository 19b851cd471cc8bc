// The ground truth: every curve against every ray. It exists only to validate
// the accelerated variants (the role of Mitsuba's ray_intersect_naive).
#pragma once

#include <span>
#include <vector>

#include "core/curve/bezier.h"
#include "core/ray/ray.h"

namespace hb {

/// Closest hit of one ray over all curves, 2^L pieces each.
Hit brute_force_hit(const std::vector<Curve>& curves, const Ray& ray, unsigned L);

/// All rays, in parallel over the rays (the result does not depend on threads).
void brute_force_trace(const std::vector<Curve>& curves, std::span<const Ray> rays, std::span<Hit> hits,
                       unsigned L);

}  // namespace hb

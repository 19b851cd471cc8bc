// Making a model's ray sets: coherent from its camera, incoherent from the
// coherent rays' hits (found with a BVH variant, whose hits equal brute
// force's; see tests/variants).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/curve/bezier.h"
#include "core/ray/ray_set.h"

namespace hb {

enum class RayKind { coherent, incoherent };
RayKind parse_ray_kind(const std::string& s);
const char* ray_kind_name(RayKind k);

struct RaySetConfig {
  unsigned width = 1024, height = 1024;
  uint64_t seed = 1;
  std::optional<Camera> camera;  ///< default: frame_bounds of the curves' bounds
  /// tnear of incoherent rays; ≤ 0 → 2 × the largest curve radius, so that a
  /// secondary ray does not report the fibre it starts on (its origin is on
  /// that fibre's centre line). Embree drops such hits the same way.
  float tnear = 0;
  unsigned levels = 3;
};

Box3f curves_bounds(const std::vector<Curve>& curves);

std::vector<Ray> make_rays(const std::vector<Curve>& curves, RayKind kind, const RaySetConfig& cfg);

}  // namespace hb

// How far two hit lists agree: what `validate` prints and what the demo and
// tests check (exactly for our variants, by rate against Embree).
#pragma once

#include <span>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/ray/ray.h"

namespace hb {

struct Agreement {
  size_t rays = 0;
  size_t hit_miss_same = 0;   ///< both hit or both miss
  size_t both_hit = 0;
  size_t same_curve = 0;      ///< of both_hit: same curve index
  size_t same_t = 0;          ///< of both_hit: t within 1e-3 relative
  size_t exact = 0;           ///< same curve and bit-identical t (or both miss)
  struct Worst {
    size_t ray;
    float t_a, t_b;
    uint32_t curve_a, curve_b;
  };
  std::vector<Worst> worst;   ///< the largest relative t differences and hit/miss flips

  double hit_miss_rate() const { return rays ? double(hit_miss_same) / double(rays) : 1.0; }
  double curve_rate() const { return both_hit ? double(same_curve) / double(both_hit) : 1.0; }
  double t_rate() const { return both_hit ? double(same_t) / double(both_hit) : 1.0; }
  double exact_rate() const { return rays ? double(exact) / double(rays) : 1.0; }
  nlohmann::json to_json() const;
};

Agreement compare_hits(std::span<const Hit> a, std::span<const Hit> b, size_t keep_worst = 5);

}  // namespace hb

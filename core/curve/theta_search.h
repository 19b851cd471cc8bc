// θ from the model: the θ of Algorithm 1 that gives a number of segments per
// curve. θ is a distance in model units, so a θ list means nothing across
// models whose sizes differ by 1000×; segments per curve does.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "core/curve/segment.h"

namespace hb {

/// Algorithm 1's exact segment count at any θ, from each curve's levels found
/// once (subdivision_thresholds): count(θ) == subdivide_curves(curves, θ).size().
class SegmentCounter {
 public:
  explicit SegmentCounter(const std::vector<Curve>& curves, unsigned max_level = kMaxSubdivisionLevel);

  /// The number of segments B_θ holds.
  size_t count(float theta) const;
  size_t curves() const { return thresholds_.size(); }
  unsigned max_level() const { return max_level_; }
  /// The most segments any θ > 0 gives (θ → 0: every curve that bends at its deepest level).
  size_t finest_count() const;
  /// The smallest θ > 0 with count(θ) ≤ segments (bisection); segments ≥ curves().
  float finest_theta_with_at_most(size_t segments) const;

 private:
  std::vector<std::array<float, kMaxSubdivisionLevel>> thresholds_;
  unsigned max_level_;
  float coarsest_ = 0;  ///< the largest threshold: θ ≥ it gives B (one segment per curve)
};

struct ThetaForCount {
  float theta = 0;
  size_t segments = 0;  ///< count(theta)
};

/// The θ whose segment count is closest to per_curve × curves: bisection over
/// θ on the exact count, a non-increasing step function of θ. A tie between
/// the counts either side of the target goes to the fewer segments (less
/// memory). θ is the smallest that gives the chosen count (a d_max of some
/// segment, so it reads back exactly), or for the finest count half the
/// smallest θ that gives fewer. An hb::Error when per_curve < 1 or above
/// finest_count() / curves.
ThetaForCount theta_for_segments_per_curve(const SegmentCounter& counter, double per_curve);

}  // namespace hb

// Follow hairs: more strands around each guide strand, the usual way sparse
// simulation guides (a TressFX asset has a few thousand) become a renderable
// head of hair. Deterministic by seed.
#pragma once

#include <cstdint>

#include "core/hair/hair_model.h"

namespace hb {

/// How densify places followers.
struct DensifyOptions {
  /// Followers per guide (k); 0 returns the guides unchanged.
  unsigned per_guide = 4;
  /// Radius of the disc around the guide root in which a follower's root lies.
  /// 0 → automatic: 0.5 × the mean distance from each guide root to its nearest
  /// other guide root, or 1% of the model's bounding-box diagonal when that is
  /// zero (a single guide, or all roots at one place).
  float root_radius = 0;
  /// The follower's offset grows linearly from 1× at the root to tip_spread× at
  /// the tip, so followers fan out as real clumps do.
  float tip_spread = 1.5f;
  /// Seed of every random choice; the same seed gives the same model.
  uint64_t seed = 1;
};

/// The guides themselves (strands 0 … G−1, unchanged) followed by k followers
/// per guide, grouped by guide: strand G + g·k + j is follower j of guide g.
/// A follower is its guide displaced by a vector perpendicular to the guide's
/// root tangent (uniform in the root_radius disc), scaled along the strand as
/// above, plus a small per-point jitter (each coordinate uniform within ±2% of
/// the root radius; none at the root); it has the guide's radii. Throws hb::Error for a negative or
/// non-finite root_radius or tip_spread, or a result beyond 2^32 − 1 points.
HairModel densify(const HairModel& guides, const DensifyOptions& options);

}  // namespace hb

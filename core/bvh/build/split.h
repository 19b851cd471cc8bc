// What a split candidate proposes for a range of build primitives: which kind
// of split, its SAH cost, and what apply() needs to partition by it.
#pragma once

#include <limits>

#include "core/math/vec.h"

namespace hb::build {

inline constexpr float kInf = std::numeric_limits<float>::infinity();

/// A binary split of prims[begin, end) found by one of the candidates.
struct Split {
  enum Kind { none, world, hair_space, cluster } kind = none;
  float cost = kInf;       ///< full SAH of the split: node term + children term
  int axis = 0, pos = 0;   ///< object splits: left iff bin(centroid[axis]) < pos
  Box3f centroids;         ///< object splits: centroid bounds the bins span
  Frame frame[2];          ///< hair space: frame[0] for both; cluster: one per side
  Box3f side_box[2];       ///< cluster: each side's bounds in its frame
  bool oriented() const { return kind == hair_space || kind == cluster; }
};

}  // namespace hb::build

// The one builder every variant shares: top-down binned SAH (Wald 2007) that
// makes a W-wide tree (W = 4, the paper's, or 8) by binary splits, splitting
// the child of largest area again until there are W (as Embree's
// BVHBuilderHair does). At each binary
// split it searches the candidates the SplitPolicy allows:
//   (a) object split in world space (AABB children),
//   (b) object split in hair space (Section 3.2),
//   (c) similar-orientation clustering (Woop et al. 2014),
// and per node the SAH decides whether the children keep AABBs or OBBs, where
// the policy allows OBBs at all. It writes a BuildTree; layouts come after.
#pragma once

#include <cstdint>
#include <vector>

#include "core/bvh/build_prim.h"
#include "core/bvh/build_tree.h"
#include "core/bvh/split_policy.h"

namespace hb {

/// Depth after which the SAH stops: halving 2^32 primitives into W children
/// takes at most 16 more levels (W ≥ 4), so no path is longer than 64 nodes and
/// the traversal stack (traversal_stack_size(W) ≥ (W − 1) · 64 + 1) suffices.
inline constexpr unsigned kMaxSahDepth = 48;

struct BuilderConfig {
  /// Most primitives in one leaf (1 … 16). A set this small always becomes a leaf.
  unsigned leaf_size = 4;
  /// Children per inner node: 4 (the paper's) or 8.
  unsigned width = 4;
  /// While a node has a free slot, a child of more than this many primitives
  /// is split again, though it would fit a leaf (Embree's hair builder fills
  /// its nodes down to one). 0 or ≥ leaf_size: only children over leaf_size,
  /// the paper's; nodes near the leaves then use few of their W slots.
  unsigned fill = 0;
  /// With fill: a child that fits a leaf is split only where its halves cost
  /// less, a leaf of n primitives costing its box's half area times
  /// (fill_leaf_cost + n), in units of one primitive's box test; 0: always
  /// split (Embree's). Where strands lie close and parallel, the halves'
  /// boxes are hardly smaller, and each is one more leaf a ray visits.
  float fill_leaf_cost = 0;
  /// Node depth after which splits stop searching and halve by index, the
  /// child of most primitives first (at most kMaxSahDepth; tests lower it).
  unsigned max_sah_depth = kMaxSahDepth;
  /// SAH bins per axis.
  unsigned bins = 16;
  /// Which candidates to search and where OBBs may stand.
  SplitPolicy policy;
  /// SAH constants (documented at SahCosts).
  SahCosts costs;
  /// Seed of every random choice: the hair-space frames and the cluster seeds.
  /// Each split draws from a generator keyed by (seed, its primitive range), so
  /// the tree depends on nothing but the input and this seed.
  uint64_t seed = 1;
  /// Ranges of at least this many primitives are split by parallel loops (TBB
  /// reductions, exact: the tree is the serial one). Tests lower it, so that a
  /// small input takes that path too.
  uint32_t parallel_split = 16384;
  /// Fill the SAH bins with SSE where the build has it; false runs the scalar
  /// reference, which gives the same tree (tests check it).
  bool simd_bins = true;
};

/// Builds over `prims` (made from `curves` by make_build_prims), reordering
/// them into leaf order.
BuildTree build_binned_sah(std::vector<BuildPrim>& prims, const std::vector<Curve>& curves,
                           const BuilderConfig& config);

}  // namespace hb

// What a build may do at each node: which split candidates it searches and
// where it may keep oriented bounds. The paper's three hierarchies differ only
// here (Section 3.2 and the list at the start of Section 4).
#pragma once

namespace hb {

enum class ObbPlacement {
  never,       ///< AABB hierarchies
  anywhere,    ///< Woop et al. 2014: OBBs wherever the SAH prefers them, leaf parents included
  inner_only,  ///< Martinek et al. 2018: only at nodes whose four children are inner nodes
};

struct SplitPolicy {
  /// Object split in hair space: frame from the dominant direction c3 − c0 of a
  /// randomly chosen primitive, randomly rotated about it (Section 3.2).
  bool hair_space_split = false;
  /// Similar-orientation clustering of Woop et al. 2014 (Section 3.2).
  bool orientation_clustering = false;
  ObbPlacement obb = ObbPlacement::never;

  static constexpr SplitPolicy aabb() { return {}; }
  static constexpr SplitPolicy woop() { return {true, true, ObbPlacement::anywhere}; }
  static constexpr SplitPolicy inner_obb() { return {true, true, ObbPlacement::inner_only}; }
  bool oriented_candidates() const { return hair_space_split || orientation_clustering; }
};

/// SAH constants. Cost of a node over set S with children C_i:
///   C_node · A(S) + C_prim · Σ A(C_i) · |C_i|,  A = half surface area.
/// Ours (the default): an OBB node costs three AABB nodes, a primitive six,
/// and oriented candidates are searched at every split. embree(): the values
/// of Embree's hair builder (bvh_builder_hair.h: travCostAligned 1,
/// travCostUnaligned 5, intCost 6), which searches oriented candidates only
/// where the best world-space split costs more than 0.7 of the range as one
/// leaf. The paper states neither.
struct SahCosts {
  float aabb_node = 1.0f;  ///< traversal of an AABB (or quantized) node
  float obb_node = 3.0f;   ///< traversal of an OBB node
  float prim = 6.0f;       ///< one primitive (curve segment) test
  /// Oriented candidates only where the best world split costs more than
  /// this times C_prim · A(S) · |S|; 0: always.
  float oriented_gate = 0.0f;

  static constexpr SahCosts embree() { return {1.0f, 5.0f, 6.0f, 0.7f}; }
};

}  // namespace hb

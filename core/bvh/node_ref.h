// A 64-bit reference to a child: its node type in the low 3 bits, as in
// Embree's BVH NodeRef, so traversal dispatches on the reference alone.
#pragma once

#include <cassert>
#include <cstdint>

namespace hb {

/// Branching factors a hierarchy may have: the paper's 4 and our 8.
inline constexpr int kMaxWidth = 8;

enum class NodeType : uint8_t {
  aabb = 0,   ///< AABBNode4, 128 B
  obb = 1,    ///< OBBNode4, 224 B (a QuantOBBNode in a hierarchy of those)
  quant = 2,  ///< QuantNode4, 56 B
  leaf = 3,   ///< run of SegmentRefs in the leaf array
  empty = 4,  ///< unused child slot
  obb4 = 5,   ///< OBBNode4 in an 8-wide hierarchy: an OBB node of at most four children (224 B)
  quant_framed = 6,  ///< FramedQuantNode, a quantized node with its own frame (80 B; 136 B 8-wide)
};

/// Bit layout (low to high):
///   inner nodes: bits 0–2 type, bits 3–63 index into that type's node array
///   leaves:      bits 0–2 type, bits 3–6 primitive count − 1 (1 … 16),
///                bits 7–63 index of the first SegmentRef in the leaf array
struct NodeRef {
  uint64_t bits = uint64_t(NodeType::empty);

  static constexpr unsigned kMaxLeafSize = 16;
  static constexpr NodeRef node(NodeType t, uint64_t index) { return {(index << 3) | uint64_t(t)}; }
  static constexpr NodeRef leaf(uint64_t first, unsigned count) {
    assert(count >= 1 && count <= kMaxLeafSize);
    return {(first << 7) | (uint64_t(count - 1) << 3) | uint64_t(NodeType::leaf)};
  }
  constexpr NodeType type() const { return NodeType(bits & 7u); }
  constexpr uint64_t index() const { return bits >> 3; }
  constexpr uint64_t leaf_first() const { return bits >> 7; }
  constexpr unsigned leaf_count() const { return unsigned((bits >> 3) & 15u) + 1; }
  constexpr bool is_empty() const { return type() == NodeType::empty; }
};
static_assert(sizeof(NodeRef) == 8);

}  // namespace hb

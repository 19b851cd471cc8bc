// The traversal's state: the stack of nodes still to visit, the frames some
// children need from their parent, and the children one visit found.
#pragma once

#include <bit>
#include <memory>
#include <new>

#include "core/bvh/bvh.h"
#include "core/bvh/leaf_boxes.h"

namespace hb {

/// Entries a traversal stack of W-wide nodes may need: W − 1 per level on a
/// path of at most 64 nodes (kMaxSahDepth, binned_sah_builder.h, bounds it), plus one.
inline constexpr int traversal_stack_size(int W) { return W == 4 ? 256 : 512; }
static_assert(traversal_stack_size(4) >= 3 * 64 + 1 && traversal_stack_size(8) >= 7 * 64 + 1);

namespace detail {

/// A node still to visit: its reference and the distance at which the ray
/// enters its box.
struct StackEntry {
  NodeRef ref;
  float entry;
};

/// Uninitialised storage for n values: a per-ray stack of constructed entries
/// would write all of them on every ray (docs/performance.md).
template <class T, int N>
struct RawArray {
  alignas(T) unsigned char bytes[sizeof(T) * N];
  void put(int i, const T& e) { std::construct_at(reinterpret_cast<T*>(bytes) + i, e); }
  const T& operator[](int i) const { return *std::launder(reinterpret_cast<const T*>(bytes) + i); }
};

/// What a child needs from its parent to be visited: a quantized node its
/// box (the frame its children decode in), a boxed leaf the ray in its frame
/// (LeafRay). 24 bytes either way, so one array carries both; a frame is
/// copied only for the children that need one.
struct ChildFrame {
  float v[6];
};
static_assert(sizeof(Box3f) == sizeof(ChildFrame) && sizeof(LeafRay) == sizeof(ChildFrame));
inline ChildFrame as_frame(const Box3f& b) { return std::bit_cast<ChildFrame>(b); }
inline ChildFrame as_frame(const LeafRay& l) { return std::bit_cast<ChildFrame>(l); }
inline Box3f as_box(const ChildFrame& f) { return std::bit_cast<Box3f>(f); }
inline LeafRay as_leaf_ray(const ChildFrame& f) { return std::bit_cast<LeafRay>(f); }

/// The children of one node that the ray enters: reference, entry distance
/// and frame (for quantized nodes and boxed leaves; any value for others).
template <int W>
struct Found {
  int n = 0;
  NodeRef ref[W];
  float entry[W];
  ChildFrame frame[W];
};

/// Where a hierarchy's quantized nodes find their frame: it has none, or the
/// paper's (the parent's box, carried on the stack), or framed ones (in the node).
enum class QuantFrames { none, parent, own };

}  // namespace detail
}  // namespace hb

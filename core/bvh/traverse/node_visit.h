// One visit of an inner node: its children's boxes tested against the ray
// (the child test of its layout, core/bvh/layout/), and those the ray enters
// written to a Found with their entry distance and, where a child needs one,
// its frame: a quantized child of the paper's layout its decoded box, a boxed
// leaf the ray in its box.
#pragma once

#include "core/bvh/bvh.h"
#include "core/bvh/leaf_boxes.h"
#include "core/bvh/traverse/stack.h"

namespace hb::detail {

template <bool Simd, QuantFrames Quant, LeafLayout Leaf, int W>
[[gnu::always_inline]] inline void visit_aabb(const AABBNode<W>& n, const RayPrecomp& r, float tfar, Found<W>& f) {
  constexpr bool Boxes = Leaf != LeafLayout::refs;
  ChildHits<W> h = Simd ? intersect_children_simd(n, r, tfar) : intersect_children_scalar(n, r, tfar);
  for (int m = h.mask; m; m &= m - 1) {
    int i = __builtin_ctz(m);
    f.ref[f.n] = n.child[i];
    f.entry[f.n] = h.entry[i];
    if (Quant == QuantFrames::parent && n.child[i].type() == NodeType::quant) f.frame[f.n] = as_frame(n.box(i));
    if (Boxes && n.child[i].type() == NodeType::leaf) f.frame[f.n] = as_frame(leaf_ray<Leaf>(r, n.box(i)));
    ++f.n;
  }
}

/// The children of a quantized node (the paper's, framed or in a quantized
/// OBB node) that the ray `r` enters, with their decoded `boxes`, into `f`. A
/// boxed leaf gets the ray in its box; a child of the paper's node its decoded
/// box, the frame it decodes in if it is quantized (framed nodes need none).
template <QuantFrames Quant, LeafLayout Leaf, int W>
[[gnu::always_inline]] inline void found_quant_children(const QuantNode<W>& q, const ChildHits<W>& h,
                                                        const DecodedBoxes<W>& boxes, const RayPrecomp& r,
                                                        Found<W>& f) {
  constexpr bool Boxes = Leaf != LeafLayout::refs;
  for (int m = h.mask; m; m &= m - 1) {
    int i = __builtin_ctz(m);
    f.ref[f.n] = q.child[i];
    f.entry[f.n] = h.entry[i];
    if (Boxes && q.child[i].type() == NodeType::leaf) f.frame[f.n] = as_frame(leaf_ray<Leaf>(r, boxes, i));
    else if constexpr (Quant != QuantFrames::own) f.frame[f.n] = as_frame(boxes.box(i));
    ++f.n;
  }
}

/// The paper's node decodes in its frame (the box its parent kept, `frame`),
/// a framed one in its own; then the same codes and children either way.
template <bool Simd, QuantFrames Quant, LeafLayout Leaf, int W>
[[gnu::always_inline]] inline void visit_quant(const BvhOf<W>& bvh, NodeRef ref, const ChildFrame& frame,
                                               const RayPrecomp& r, float tfar, Found<W>& f) {
  DecodedBoxes<W> boxes;
  ChildHits<W> h;
  const QuantNode<W>* q;
  if constexpr (Quant == QuantFrames::own) {
    const FramedQuantNode<W>& n = bvh.framed_quant_nodes[ref.index()];
    q = &n.q;
    h = Simd ? intersect_children_simd(n, r, tfar, boxes) : intersect_children_scalar(n, r, tfar, boxes);
  } else {
    q = &bvh.quant_nodes[ref.index()];
    const Box3f own = as_box(frame);
    h = Simd ? intersect_children_simd(*q, own, r, tfar, boxes) : intersect_children_scalar(*q, own, r, tfar, boxes);
  }
  found_quant_children<Quant, Leaf>(*q, h, boxes, r, f);
}

/// A quantized OBB node: the ray rotated into its frame, then its children
/// tested as a framed quantized node's; a boxed leaf gets the rotated ray in
/// its decoded box.
template <bool Simd, LeafLayout Leaf, int W>
[[gnu::always_inline]] inline void visit_quant_obb(const QuantOBBNode<W>& n, const RayPrecomp& r, float tfar,
                                                   Found<W>& f) {
  const RayPrecomp local = rotated_ray(r, n);
  DecodedBoxes<W> boxes;
  ChildHits<W> h = Simd ? intersect_children_simd(n.q, local, tfar, boxes)
                        : intersect_children_scalar(n.q, local, tfar, boxes);
  found_quant_children<QuantFrames::own, Leaf>(n.q.q, h, boxes, local, f);
}

/// The children of an OBB node of N slots that the ray enters, into `f`
/// (with boxed leaves, each with the ray in its box: read only for leaves).
template <bool Simd, LeafLayout Leaf, int N, int W>
[[gnu::always_inline]] inline void visit_obb(const OBBNode<N>& n, const RayPrecomp& r, float tfar, Found<W>& f) {
  constexpr bool Boxes = Leaf != LeafLayout::refs;
  UnitRays<N> unit;
  UnitRays<N>* want = Boxes ? &unit : nullptr;
  ChildHits<N> h = Simd ? intersect_children_simd(n, r, tfar, want) : intersect_children_scalar(n, r, tfar, want);
  if constexpr (Boxes) to_leaf_rays<Simd, Leaf>(unit);
  for (int m = h.mask; m; m &= m - 1) {
    int i = __builtin_ctz(m);
    f.ref[f.n] = n.child[i];
    f.entry[f.n] = h.entry[i];
    if constexpr (Boxes) f.frame[f.n] = as_frame(leaf_ray<Leaf>(unit, i));
    ++f.n;
  }
}

}  // namespace hb::detail

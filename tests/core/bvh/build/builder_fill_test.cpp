// BuilderConfig::fill: while a node has a free slot, a child of more than
// `fill` primitives is split again. Without it (0, or ≥ leaf_size) a node
// with a free slot has only children that fit a leaf; with it (and no leaf
// cost), only children of at most `fill`. Leaves never exceed leaf_size, and
// fill = leaf_size is the paper's builder, tree for tree.
#include <gtest/gtest.h>

#include <algorithm>

#include "core/bvh/binned_sah_builder.h"
#include "core/bvh/node_writer.h"
#include "core/hair/generate.h"

namespace hb {
namespace {

BuildTree build(const std::vector<Curve>& curves, const std::vector<SegmentRef>& refs, SplitPolicy policy,
                unsigned width, unsigned leaf_size, unsigned fill, float fill_leaf_cost = 0) {
  std::vector<BuildPrim> prims = make_build_prims(curves, refs);
  BuilderConfig cfg;
  cfg.policy = policy;
  cfg.width = width;
  cfg.leaf_size = leaf_size;
  cfg.fill = fill;
  cfg.fill_leaf_cost = fill_leaf_cost;
  return build_binned_sah(prims, curves, cfg);
}

size_t leaf_count(const BuildTree& tree) {
  size_t n = tree.root.leaf ? 1 : 0;
  for (const BuildNode& node : tree.nodes)
    for (int i = 0; i < node.child_count; ++i) n += tree.child(node, i).leaf;
  return n;
}

/// Checks the slots rule over every node; returns the mean children per node.
double check_slots(const BuildTree& tree, unsigned width, unsigned leaf_size, unsigned split_above) {
  size_t children = 0;
  for (const BuildNode& n : tree.nodes) {
    children += n.child_count;
    unsigned largest = 0;
    for (int i = 0; i < n.child_count; ++i) {
      const BuildChild& c = tree.child(n, i);
      if (c.leaf) { EXPECT_LE(c.count, leaf_size) << "a leaf over leaf_size"; }
      largest = std::max(largest, c.count);
    }
    if (n.child_count < width) {
      EXPECT_LE(largest, split_above) << "a node with a free slot kept a child it should have split ("
                                      << int(n.child_count) << " of " << width << " slots)";
    }
  }
  return double(children) / double(tree.nodes.size());
}

TEST(BuilderFill, NodesWithAFreeSlotHoldOnlyChildrenOfAtMostFill) {
  const std::vector<Curve> curves = catmull_rom_curves(generate_hair(HairStyle::fur, 400, 5));
  const std::vector<SegmentRef> refs = subdivide_curves(curves, 0.02f, 3);
  ASSERT_GT(refs.size(), 2000u);
  for (SplitPolicy policy : {SplitPolicy::aabb(), SplitPolicy::woop(), SplitPolicy::inner_obb()})
    for (unsigned width : {4u, 8u}) {
      const double paper = check_slots(build(curves, refs, policy, width, 16, 0), width, 16, 16);
      const double filled = check_slots(build(curves, refs, policy, width, 16, 1), width, 16, 1);
      check_slots(build(curves, refs, policy, width, 16, 4), width, 16, 4);
      // Near the leaves the paper's nodes leave slots free; filled ones use them.
      EXPECT_GT(filled, paper + 0.5) << width << "-wide";
    }
}

// With a leaf cost, a child that fits a leaf may stay whole though a slot is
// free (so only children over leaf_size are split for sure), and it does
// where strands run close and parallel: fewer leaves than splitting always, more than
// the paper's, on every policy and width.
TEST(BuilderFill, ALeafCostKeepsSomeLeavesWhole) {
  // Each strand with three followers a hair's breadth away, as densified grooms have.
  std::vector<Curve> curves = catmull_rom_curves(generate_hair(HairStyle::wavy, 100, 5));
  const size_t n = curves.size();
  for (int f = 1; f <= 3; ++f)
    for (size_t i = 0; i < n; ++i) {
      Curve c = curves[i];
      for (Vec4f& p : c.cp) p = p + Vec4f{1e-4f * float(f), 0.0f, 1e-4f * float(f), 0.0f};
      curves.push_back(c);
    }
  const std::vector<SegmentRef> refs = subdivide_curves(curves, 0.02f, 3);
  for (SplitPolicy policy : {SplitPolicy::aabb(), SplitPolicy::woop(), SplitPolicy::inner_obb()})
    for (unsigned width : {4u, 8u}) {
      const BuildTree paper = build(curves, refs, policy, width, 16, 0);
      const BuildTree always = build(curves, refs, policy, width, 16, 1, 0);
      const BuildTree costed = build(curves, refs, policy, width, 16, 1, 16);
      check_slots(costed, width, 16, 16);
      EXPECT_LT(leaf_count(costed), leaf_count(always)) << width << "-wide";
      EXPECT_GT(leaf_count(costed), leaf_count(paper)) << width << "-wide";
    }
}

TEST(BuilderFill, FillOfLeafSizeOrMoreIsThePapersTree) {
  const std::vector<Curve> curves = catmull_rom_curves(generate_hair(HairStyle::curly, 60, 2));
  const std::vector<SegmentRef> refs = subdivide_curves(curves, 0.02f, 3);
  auto hash = [&](unsigned fill) {
    const BuildTree t = build(curves, refs, SplitPolicy::woop(), 8, 8, fill);
    return write_nodes<8>(t, std::make_shared<const std::vector<Curve>>(curves), 3, LayoutConfig{}).hash();
  };
  const uint64_t paper = hash(0);
  EXPECT_EQ(hash(8), paper);
  EXPECT_EQ(hash(16), paper);
  EXPECT_NE(hash(1), paper) << "fill 1 must change a tree of leaves of 8";
}

}  // namespace
}  // namespace hb

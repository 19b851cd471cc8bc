// The build's parallel splits (TBB reductions over the primitives of a large
// range) and its SSE binning change how the tree is found, not which: every
// policy gives the serial scalar tree, bit for bit, at any thread count.
// - The threshold is lowered to 64 primitives, so the model runs thousands of
//   parallel splits, each cut into many chunks, beside subtree tasks (its root
//   is over 4 × 4096 primitives).
// - Each curve is there twice, once reversed, for equal boxes in the bins.
// - The reference is the scalar path with no parallel split, the builder's
//   own serial definition.
// - Partial results are joined only where TBB steals a chunk, so at 2 and 4
//   threads the joins run often, but not at fixed places.
// Not reached here: a tie of the cluster seed's argmin between two chunks. The
// join keeps the earlier chunk's, as the serial loop keeps the first; a join
// changed to keep the later one still passed, so that order rests on reading.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <algorithm>
#include <limits>

#include "core/bvh/binned_sah_builder.h"
#include "core/bvh/node_writer.h"
#include "core/hair/generate.h"

namespace hb {
namespace {

struct Built {
  uint64_t hash;
  std::vector<SegmentRef> prims;
};

Built build(const std::shared_ptr<const std::vector<Curve>>& curves, const std::vector<SegmentRef>& refs,
            SplitPolicy policy, unsigned threads, uint32_t parallel_split, bool simd_bins) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  std::vector<BuildPrim> prims = make_build_prims(*curves, refs);
  BuilderConfig cfg;
  cfg.policy = policy;
  cfg.parallel_split = parallel_split;
  cfg.simd_bins = simd_bins;
  const BuildTree tree = build_binned_sah(prims, *curves, cfg);
  LayoutConfig layout;
  layout.quantize = policy.obb == ObbPlacement::inner_only;
  return {write_nodes<4>(tree, curves, 3, layout).hash(), tree.prims};
}

TEST(BuilderParallel, ParallelSplitsAndSseBinsGiveTheSerialScalarTree) {
  std::vector<Curve> hair = catmull_rom_curves(generate_hair(HairStyle::curly, 150, 3));
  const size_t n = hair.size();
  for (size_t i = 0; i < n; ++i) hair.push_back(Curve{{hair[i].cp[3], hair[i].cp[2], hair[i].cp[1], hair[i].cp[0]}});
  auto curves = std::make_shared<const std::vector<Curve>>(std::move(hair));
  const std::vector<SegmentRef> refs = subdivide_curves(*curves, 0.02f, 3);
  ASSERT_GT(refs.size(), 4u * 4096) << "too few primitives for subtree tasks beside the parallel splits";
  constexpr uint32_t kSerial = std::numeric_limits<uint32_t>::max();
  for (SplitPolicy policy : {SplitPolicy::aabb(), SplitPolicy::woop(), SplitPolicy::inner_obb()}) {
    const Built reference = build(curves, refs, policy, 1, kSerial, false);
    for (unsigned threads : {1u, 2u, 4u})
      for (bool simd : {false, true}) {
        const Built b = build(curves, refs, policy, threads, 64, simd);
        EXPECT_EQ(b.hash, reference.hash) << threads << " threads, simd bins " << simd;
        EXPECT_TRUE(b.prims == reference.prims) << threads << " threads, simd bins " << simd;
      }
    EXPECT_EQ(build(curves, refs, policy, 2, kSerial, true).hash, reference.hash) << "SSE bins alone";
  }
}

// Subtree tasks append nodes, children and OBBs to shared lists at once: each
// node must own a run of exactly child_count children (and OBBs, if
// oriented), the runs tiling the lists with no gap or overlap, every run no
// wider than the tree, and the children's primitives adding up to the node's.
TEST(BuilderParallel, EachNodeOwnsARunOfChildrenSizedByItsCount) {
  auto curves =
      std::make_shared<const std::vector<Curve>>(catmull_rom_curves(generate_hair(HairStyle::curly, 300, 3)));
  const std::vector<SegmentRef> refs = subdivide_curves(*curves, 0.02f, 3);
  ASSERT_GT(refs.size(), 4u * 4096) << "too few primitives for subtree tasks";
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
  for (unsigned width : {4u, 8u}) {
    std::vector<BuildPrim> prims = make_build_prims(*curves, refs);
    BuilderConfig cfg;
    cfg.policy = SplitPolicy::woop();
    cfg.width = width;
    const BuildTree tree = build_binned_sah(prims, *curves, cfg);
    ASSERT_GT(tree.nodes.size(), 100u);
    std::vector<int> child_owner(tree.children.size(), -1), obb_owner(tree.obbs.size(), -1);
    size_t oriented = 0;
    for (size_t k = 0; k < tree.nodes.size(); ++k) {
      const BuildNode& n = tree.nodes[k];
      ASSERT_GE(n.child_count, 2u);
      ASSERT_LE(n.child_count, width);
      ASSERT_LE(n.first + n.child_count, tree.children.size());
      for (int i = 0; i < n.child_count; ++i) {
        EXPECT_EQ(child_owner[n.first + i], -1) << "child " << n.first + i << " in two nodes' runs";
        child_owner[n.first + i] = int(k);
      }
      if (n.oriented) {
        ++oriented;
        ASSERT_LE(n.obbs + n.child_count, tree.obbs.size());
        for (int i = 0; i < n.child_count; ++i) {
          EXPECT_EQ(obb_owner[n.obbs + i], -1) << "OBB " << n.obbs + i << " in two nodes' runs";
          obb_owner[n.obbs + i] = int(k);
        }
      }
    }
    // Depth first, the leaves' ranges follow each other from 0 to the end,
    // and an inner child counts its children's primitives.
    uint32_t next = 0;
    auto walk = [&](auto&& self, const BuildChild& c) -> void {
      if (c.leaf) {
        EXPECT_EQ(c.index, next);
        next += c.count;
        return;
      }
      const BuildNode& n = tree.nodes[c.index];
      uint32_t sum = 0;
      for (int i = 0; i < n.child_count; ++i) {
        sum += tree.child(n, i).count;
        self(self, tree.child(n, i));
      }
      EXPECT_EQ(sum, c.count);
    };
    walk(walk, tree.root);
    EXPECT_EQ(next, refs.size());
    EXPECT_GT(oriented, 0u) << "no oriented node: the OBB runs untested";
    EXPECT_EQ(std::count(child_owner.begin(), child_owner.end(), -1), 0) << "children no node owns";
    EXPECT_EQ(std::count(obb_owner.begin(), obb_owner.end(), -1), 0) << "OBBs no node owns";
  }
}

}  // namespace
}  // namespace hb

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

}  // namespace
}  // namespace hb

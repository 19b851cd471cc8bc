// The builder's depth bound: past max_sah_depth it halves by index, the child
// of most primitives first, so every level divides a node's primitives about
// W ways and no path outgrows the traversal stack (traversal_stack_size). On
// curves in geometric progression, where the largest box is always the one
// holding the largest curves, halving that child instead would leave half the
// primitives one level down at every level: log2 n levels, not log_W n.
#include <gtest/gtest.h>

#include <cmath>

#include "core/bvh/binned_sah_builder.h"
#include "core/bvh/node_writer.h"
#include "core/bvh/statistics.h"
#include "core/bvh/traversal.h"
#include "core/intersect/brute_force.h"
#include "tests/test_util.h"

namespace hb {
namespace {

template <int W>
void check_halving_depth() {
  std::vector<Curve> curves;
  for (int i = 0; i < 2000; ++i) {
    const float x = std::pow(1.04f, float(i));
    const Vec4f a{{x, 0, 0}, 0.01f}, b{{x, 0.1f, 0}, 0.01f};
    curves.push_back(Curve{{a, a, b, b}});
  }
  auto shared = std::make_shared<const std::vector<Curve>>(curves);
  std::vector<SegmentRef> refs = subdivide_curves(curves, INFINITY, 3);
  std::vector<BuildPrim> prims = make_build_prims(curves, refs);
  BuilderConfig cfg;
  cfg.width = W;
  cfg.leaf_size = 1;
  cfg.max_sah_depth = 0;  // halve from the root
  cfg.policy = SplitPolicy::woop();
  const BuildTree tree = build_binned_sah(prims, curves, cfg);
  const BvhOf<W> bvh = write_nodes<W>(tree, shared, 3, LayoutConfig{});
  const unsigned depth = compute_statistics(bvh).depth;
  const unsigned levels = unsigned(std::ceil(std::log(double(curves.size())) / std::log(double(W))));
  EXPECT_LE(depth, levels + 2) << W << "-wide: halving must divide every node about " << W << " ways";

  std::vector<Ray> rays;
  for (int i = 0; i < 2000; i += 7) {
    const float x = std::pow(1.04f, float(i));
    rays.push_back(Ray{{x, 0.05f, 5}, {0, 0, -1}});  // straight at curve i
    rays.push_back(Ray{{-1, 0.05f, 0}, {1, 0, 0}});   // along all of them
  }
  std::vector<Hit> truth(rays.size()), got(rays.size());
  brute_force_trace(curves, rays, truth, 3);
  // The default layout's kernel only: a dispatch on the layout (with_layout)
  // would compile every layout's, for minutes under the sanitizers.
  const TraversalLayout layout = traversal_layout(bvh);
  ASSERT_EQ(layout.quant, QuantFrames::none);
  ASSERT_EQ(layout.leaf, LeafLayout::refs);
  TraversalCounters counters;
  for (size_t i = 0; i < rays.size(); ++i)
    traverse_as<W, false, true, QuantFrames::none, LeafLayout::refs>(bvh, RayPrecomp(rays[i]), got[i], counters);
  EXPECT_TRUE(test::same_hits(rays, truth, got, 0.0f)) << W << "-wide";
}

TEST(BuilderDepth, HalvingDividesEveryNodeWWays4Wide) { check_halving_depth<4>(); }
TEST(BuilderDepth, HalvingDividesEveryNodeWWays8Wide) { check_halving_depth<8>(); }

}  // namespace
}  // namespace hb

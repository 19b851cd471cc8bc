// Rays in turn (traverse_in_turn) on spans of any length: more rays than a
// variant's tile, fewer than the walks in turn, none, and two degenerate rays
// among them. Each ray must get the hit and the counters it gets alone
// (traverse_as): the walks share nothing but the context. The paper's
// quantized nodes take their frame from the stack, so a walk that read
// another's frames would show there.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/bvh/binned_sah_builder.h"
#include "core/bvh/node_writer.h"
#include "core/bvh/traversal.h"
#include "tests/test_util.h"

namespace hb {
namespace {

constexpr int W = 8;
using Ctx = TraversalContext<W, true, true, LeafLayout::refs>;

BvhOf<W> build(const std::vector<Curve>& curves, bool quantize) {
  auto shared = std::make_shared<const std::vector<Curve>>(curves);
  const std::vector<SegmentRef> refs = subdivide_curves(curves, 0.05f, 3);
  std::vector<BuildPrim> prims = make_build_prims(curves, refs);
  BuilderConfig cfg;
  cfg.width = W;
  cfg.leaf_size = 4;
  LayoutConfig layout;
  layout.quantize = quantize;
  return write_nodes<W>(build_binned_sah(prims, curves, cfg), shared, 3, layout);
}

bool same_bits(const Hit& a, const Hit& b) {
  return std::memcmp(&a.t, &b.t, sizeof a.t) == 0 && a.curve == b.curve && std::memcmp(&a.u, &b.u, sizeof a.u) == 0;
}

// Two layouts' kernels only (a dispatch on the layout would compile every
// one's, for minutes under the sanitizers).
template <QuantFrames Quant>
void check_every_span_length() {
  const std::vector<Curve> curves = test::random_hair(3000, 11);
  const BvhOf<W> bvh = build(curves, Quant == QuantFrames::parent);
  ASSERT_EQ(traversal_layout(bvh).quant, Quant);
  ASSERT_EQ(traversal_layout(bvh).leaf, LeafLayout::refs);
  std::vector<Ray> rays = test::random_rays(300, 12);
  rays[5].dir = {0, 0, 0};  // degenerate: it must miss and make room for the next ray
  rays[6].tnear = 10.0f;  // tnear > tfar: refused at its start too
  rays[6].tfar = 1.0f;
  const Ctx ctx(bvh);
  // Each ray alone: its hit, and its counters.
  std::vector<Hit> alone(rays.size());
  std::vector<TraversalCounters> alone_counters(rays.size());
  unsigned hits = 0;
  for (size_t i = 0; i < rays.size(); ++i) {
    traverse_as<W, true, true, Quant, LeafLayout::refs>(ctx, RayPrecomp(rays[i]), alone[i], alone_counters[i]);
    hits += alone[i].valid();
  }
  ASSERT_GT(hits, 30u) << "the rays must hit something for the test to say anything";
  EXPECT_FALSE(alone[5].valid());
  EXPECT_FALSE(alone[6].valid());
  // 300 rays (more than a tile's kTileRays), 5 (fewer than the walks), 1 and 0.
  for (const size_t n : {rays.size(), size_t(5), size_t(1), size_t(0)}) {
    TraversalCounters want;
    for (size_t i = 0; i < n; ++i) want += alone_counters[i];
    for (int k = 1; k <= kMaxRaysInTurn; ++k) {
      const std::string what = std::to_string(n) + " rays, " + std::to_string(k) + " in turn";
      std::vector<Hit> got(n, Hit{0.5f, 7, 0.5f});  // stale hits: each ray must start from none
      TraversalCounters counters;
      traverse_in_turn<W, true, true, Quant, LeafLayout::refs>(
          ctx, std::span<const Ray>(rays.data(), n), std::span<Hit>(got), k, counters);
      for (size_t i = 0; i < n; ++i) EXPECT_TRUE(same_bits(got[i], alone[i])) << what << ": ray " << i;
      EXPECT_EQ(test::counter_values(counters), test::counter_values(want)) << what;
    }
  }
}

TEST(RaysInTurn, EverySpanLengthGivesEachRayItsOwnHitAndCounters) { check_every_span_length<QuantFrames::none>(); }
TEST(RaysInTurn, QuantizedNodesTakeTheirOwnWalksFrames) { check_every_span_length<QuantFrames::parent>(); }

}  // namespace
}  // namespace hb

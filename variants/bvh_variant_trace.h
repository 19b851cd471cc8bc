// The half of BvhVariant that depends on the width: writing the nodes and
// choosing the traversal kernels. Each width's instantiations live in their
// own file (bvh_variant_trace4.cpp, bvh_variant_trace8.cpp) so that the two
// compile in parallel; together they are most of the variants' build time.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

#include <chrono>

#include "core/bvh/statistics.h"
#include "variants/bvh_variant.h"

namespace hb {

template <int W>
void BvhVariant::finish_build(BvhOf<W>& out, const BuildTree& tree, std::shared_ptr<const std::vector<Curve>> curves,
                              unsigned levels, const LayoutConfig& layout) {
  auto t2 = std::chrono::steady_clock::now();
  out = write_nodes<W>(tree, std::move(curves), levels, layout);
  report_.compress_seconds = seconds_since(t2);
  report_.primitives = tree.prims.size();

  // Under our costs whatever the build's, so that sah_cost compares across builds.
  BvhStatistics st = compute_statistics(out, SahCosts{});
  report_.memory = out.memory();
  report_.aabb_nodes = st.aabb_nodes;
  report_.quant_nodes = st.quant_nodes;
  report_.obb_nodes = st.obb_nodes;
  report_.leaves = st.leaves;
  report_.depth = st.depth;
  report_.sah_cost = st.sah_cost;
  report_.bvh_hash = out.hash();
  pick_trace(out);
}

template <bool Count, bool Simd, int W, QuantFrames Quant, LeafLayout Leaf, bool Cull>
void BvhVariant::trace_tiles(const BvhVariant& v, std::span<const Ray> rays, std::span<Hit> hits,
                             TraversalCounters* total) {
  const BvhOf<W>& bvh = [&]() -> const BvhOf<W>& {
    if constexpr (W == 8) return v.bvh8_;
    else return v.bvh_;
  }();
  tbb::combinable<TraversalCounters> per_thread;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, rays.size(), kTileRays), [&](const tbb::blocked_range<size_t>& r) {
    TraversalCounters local;
    const TraversalContext<W, Count, Simd, Leaf, Cull> ctx(bvh, v.leaf_tests16_);
    // Rays in turn only with the SIMD kernels, so the scalar reference
    // instantiates one traversal loop.
    if (Simd && v.opt_.rays_in_turn > 1) {
      if constexpr (Simd)
        traverse_in_turn<W, Count, Simd, Quant, Leaf, Cull>(ctx, rays.subspan(r.begin(), r.size()),
                                                            hits.subspan(r.begin(), r.size()),
                                                            int(v.opt_.rays_in_turn), local);
    } else {
      for (size_t i = r.begin(); i != r.end(); ++i) {
        hits[i] = Hit{};
        traverse_as<W, Count, Simd, Quant, Leaf, Cull>(ctx, RayPrecomp(rays[i]), hits[i], local);
      }
    }
    if constexpr (Count) per_thread.local() += local;
  });
  if constexpr (Count) per_thread.combine_each([&](const TraversalCounters& c) { *total += c; });
}

template <int W>
void BvhVariant::pick_trace(const BvhOf<W>& bvh) {
  leaf_tests16_ = opt_.simd && opt_.tests16 && have_leaf_tests16();
  // The ISA the boxed leaves' tests run in, for the results' provenance.
  if (bvh.leaf_layout != LeafLayout::refs && opt_.simd && kSimdPieces)
    report_.extra["leaf_test_lanes"] = detail::uses_leaf_tests16(bvh, opt_.simd, leaf_tests16_) ? 16 : 8;
  auto pick = [&]<bool Simd>() {
    with_layout(traversal_layout(bvh), [&]<QuantFrames Q, LeafLayout L>() {
      trace_ = &trace_tiles<false, Simd, W, Q, L, true>;
      trace_counted_ = &trace_tiles<true, Simd, W, Q, L, true>;
      // Without the cull only for the paper's leaves, the ablation's case.
      if constexpr (L == LeafLayout::refs) {
        if (!opt_.cull) {
          trace_ = &trace_tiles<false, Simd, W, Q, L, false>;
          trace_counted_ = &trace_tiles<true, Simd, W, Q, L, false>;
        }
      }
    });
  };
  if (opt_.simd) pick.template operator()<true>();
  else pick.template operator()<false>();
}

}  // namespace hb

// What every split candidate reads: the primitives, their curves, the
// configuration and the per-primitive boxes of the current candidate frame,
// with the bounds and random frames they are judged by.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "core/bvh/binned_sah_builder.h"
#include "core/bvh/build/parallel_loops.h"
#include "core/math/random.h"

namespace hb::build {

/// Most SAH bins per axis.
inline constexpr unsigned kMaxBins = 32;

struct BuildContext {
  std::vector<BuildPrim>& prims;
  const std::vector<Curve>& curves;
  const BuilderConfig& cfg;
  /// SAH bins per axis, cfg.bins clamped to 2 … kMaxBins.
  unsigned bins;
  ParallelLoops loops;
  /// Per-primitive boxes in a hair-space candidate frame, moved with prims.
  std::vector<Box3f> scratch;

  BuildContext(std::vector<BuildPrim>& p, const std::vector<Curve>& c, const BuilderConfig& config)
      : prims(p), curves(c), cfg(config), bins(std::clamp(config.bins, 2u, kMaxBins)),
        loops{config.parallel_split}, scratch(p.size()) {}

  /// A primitive's padded bounds in a frame, from its curve.
  Box3f bounds_in(const BuildPrim& p, const Frame& f) const {
    return segment_bounds_in(curves[p.ref.curve()], p.ref, f);
  }
  /// Asks for the curve of primitive i + kAhead: loops over a range read the
  /// curves in primitive order, which is spatial, not the curve array's order,
  /// and a model larger than the cache would otherwise wait on each.
  static constexpr uint32_t kAhead = 16;
  void prefetch_curve(uint32_t i, uint32_t end) const {
    if (i + kAhead < end) {
      const char* c = reinterpret_cast<const char*>(&curves[prims[i + kAhead].ref.curve()]);
      __builtin_prefetch(c);
      __builtin_prefetch(c + sizeof(Curve) - 1);  // a curve may straddle two cache lines
    }
  }
  Box3f world_bounds(uint32_t begin, uint32_t end) const {
    return loops.union_of(begin, end, [&](uint32_t i) -> const Box3f& { return prims[i].box; });
  }
  Box3f frame_bounds(uint32_t begin, uint32_t end, const Frame& f) const {
    return loops.reduce(
        begin, end, Box3f{},
        [&](uint32_t b, uint32_t e, Box3f& acc) {
          for (uint32_t i = b; i < e; ++i) {
            prefetch_curve(i, e);
            acc.extend(bounds_in(prims[i], f));
          }
        },
        ParallelLoops::joined);
  }
  /// The generator of a range's random choices: keyed by the seed and the
  /// range alone, so the tree does not depend on the order of the work.
  Rng rng_for(uint32_t begin, uint32_t end, uint64_t salt) const {
    return Rng(mix64(cfg.seed ^ mix64((uint64_t(begin) << 32) | end)), salt);
  }
  /// Hair space of a random primitive of the range: its dominant direction,
  /// randomly rotated about it.
  Frame random_hair_space(Rng& rng, uint32_t begin, uint32_t end) const {
    const BuildPrim& p = prims[begin + rng.below(end - begin)];
    float angle = rng.uniform(0.0f, 2.0f * std::numbers::pi_v<float>);
    return Frame::from_z(p.dir).rotated_about_z(std::cos(angle), std::sin(angle));
  }
};

}  // namespace hb::build

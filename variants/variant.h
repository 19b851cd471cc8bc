// The one interface the harness sees: build once, trace batches of rays,
// report statistics. Virtual dispatch happens once per batch, never per ray.
#pragma once

#include <chrono>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/bvh/memory_bytes.h"
#include "core/bvh/traverse/counters.h"
#include "core/curve/bezier.h"
#include "core/ray/ray.h"

namespace hb {

/// 8×8 tiles of coherent rays are 64 consecutive rays: the grain of parallel tracing.
inline constexpr size_t kTileRays = 64;

/// Wall-clock seconds since t0 (build-time figures).
inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct VariantParams {
  /// Curvature threshold θ of Algorithm 1, model units; +inf means B.
  float theta = std::numeric_limits<float>::infinity();
  unsigned leaf_size = 4;  ///< most primitives per leaf
  unsigned levels = 3;     ///< L: 2^L line pieces per curve
  uint64_t seed = 1;       ///< seed of the build's random choices
  nlohmann::json options = nlohmann::json::object();  ///< variant-specific (e.g. Embree's hair_accel)
};

/// What a build reports. Optional fields are absent where a variant cannot
/// know them (Embree keeps no per-type counts of our kind): never zero-filled.
struct BuildReport {
  uint64_t primitives = 0;
  double prim_gen_seconds = 0, build_seconds = 0, compress_seconds = 0;
  MemoryBytes memory;
  std::optional<uint64_t> aabb_nodes, quant_nodes, obb_nodes, leaves;
  std::optional<unsigned> depth;
  std::optional<double> sah_cost;
  std::optional<uint64_t> bvh_hash;
  nlohmann::json extra = nlohmann::json::object();  ///< variant-specific provenance
};

class Variant {
 public:
  virtual ~Variant() = default;
  virtual void build(std::shared_ptr<const std::vector<Curve>> curves, const VariantParams& params) = 0;
  /// Closest hits of all rays, in parallel over 8×8-ray tiles (64 consecutive rays).
  virtual void trace(std::span<const Ray> rays, std::span<Hit> hits) const = 0;
  /// The same hits through the counting kernel; nullopt where the variant has no counters.
  virtual std::optional<TraversalCounters> trace_counted(std::span<const Ray> rays, std::span<Hit> hits) const = 0;
  virtual const BuildReport& report() const = 0;
};

}  // namespace hb

// A BVH variant of our own, as a composition of core parts: a primitive set,
// a split policy and a node layout. "Segments at θ, Quant policy, quantized
// layout" is Quant(Bθ).
#pragma once

#include "core/bvh/binned_sah_builder.h"
#include "core/bvh/node_writer.h"
#include "core/bvh/traversal.h"
#include "variants/variant.h"

namespace hb {

enum class PrimitiveSet {
  curves,    ///< B: one primitive per input Bézier curve (θ is ignored)
  segments,  ///< B_θ: Algorithm 1's segments for the run's θ
};

struct Composition {
  PrimitiveSet prims = PrimitiveSet::curves;
  SplitPolicy policy;
  LayoutConfig layout;
};

/// What a composition's options choose (the table in bvh_variant.cpp maps
/// each option onto one field).
struct BvhOptions {
  bool simd = true;                    ///< kernel: simd or avx2, or scalar (the reference)
  bool tests16 = true;                 ///< kernel simd: 16-lane leaf tests where the CPU has them
  LeafLayout leaf = LeafLayout::refs;  ///< leaf: refs, boxes, obbs or axis-obbs
  unsigned width = 4;                  ///< width: 4 or 8
  bool framed_quant = false;           ///< quant_frame: parent (false) or own
  bool cull = true;                    ///< cull: on, or off (the paper's leaf test)
  SahCosts costs;                      ///< sah: ours, or embree
  unsigned fill = 0;                   ///< fill: split children of more than this while slots are free
  unsigned fill_cost = 16;             ///< fill_cost: a leaf visit's cost in box tests (0: split always)
  bool quant_obb = false;              ///< obb_node: full (false) or quantized
  unsigned rays_in_turn = 1;           ///< rays_in_turn: rays a thread traces in turn (traverse_in_turn)
};

class BvhVariant final : public Variant {
 public:
  BvhVariant(Composition c, std::string name) : comp_(c), name_(std::move(name)) {}
  void build(std::shared_ptr<const std::vector<Curve>> curves, const VariantParams& params) override;
  void trace(std::span<const Ray> rays, std::span<Hit> hits) const override;
  std::optional<TraversalCounters> trace_counted(std::span<const Ray> rays, std::span<Hit> hits) const override;
  const BuildReport& report() const override { return report_; }
  /// The hierarchy as built: 4-wide (the paper's, option width 4) or 8-wide.
  unsigned width() const { return opt_.width; }
  const Bvh& bvh() const { return bvh_; }
  const Bvh8& bvh8() const { return bvh8_; }

 private:
  template <int W>
  void finish_build(BvhOf<W>& out, const BuildTree& tree, std::shared_ptr<const std::vector<Curve>> curves,
                    unsigned levels, const LayoutConfig& layout);
  /// Traces rays into hits, summing counters into *total when counting.
  using TraceFn = void (*)(const BvhVariant&, std::span<const Ray>, std::span<Hit>, TraversalCounters*);
  template <bool Count, bool Simd, int W, QuantFrames Quant, LeafLayout Leaf, bool Cull>
  static void trace_tiles(const BvhVariant& v, std::span<const Ray> rays, std::span<Hit> hits,
                          TraversalCounters* total);
  /// The trace functions of the hierarchy just built, uncounted and counted.
  template <int W>
  void pick_trace(const BvhOf<W>& bvh);

  Composition comp_;
  std::string name_;  ///< the registry name, for its declared options
  BvhOptions opt_;  ///< as the last build's options chose; width 4 fills bvh_, 8 bvh8_
  Bvh bvh_;
  Bvh8 bvh8_;
  /// Chosen when it is built, so that no ray asks the width, kernel or layout.
  TraceFn trace_ = nullptr, trace_counted_ = nullptr;
  bool leaf_tests16_ = false;  ///< boxed leaves take the 16-lane tests (leaf_boxes16.h)
  BuildReport report_;
};

}  // namespace hb

#include "variants/registry.h"

namespace hb {
/// The options a composition accepts: every one "kernel", "leaf", "width",
/// "cull" and "sah", those with quantized nodes also "quant_frame".
std::vector<VariantOption> bvh_variant_options(bool quantized);

/// The options of variant `info` (values given in `options`, else the
/// defaults), each also written to `extra` for the build's provenance; an
/// hb::Error for a value refused or a combination not built.
BvhOptions decode_options(const VariantInfo& info, const nlohmann::json& options, bool quantized,
                          nlohmann::json& extra);

/// The registry entry of a composition; it uses θ exactly when it is over segments.
VariantInfo bvh_variant(std::string name, std::string paper_name, std::string description, Composition c);
}  // namespace hb

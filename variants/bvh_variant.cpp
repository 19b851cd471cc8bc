#include "variants/bvh_variant.h"

#include <chrono>

#include "core/curve/segment.h"
#include "core/error.h"

namespace hb {

void BvhVariant::build(std::shared_ptr<const std::vector<Curve>> curves, const VariantParams& params) {
  if (params.levels > kMaxPieceLevel)
    throw Error("--levels " + std::to_string(params.levels) + " is above the supported " +
                std::to_string(kMaxPieceLevel));
  if (params.leaf_size < 1 || params.leaf_size > NodeRef::kMaxLeafSize)
    throw Error("--leaf-size " + std::to_string(params.leaf_size) + " is outside 1 … 16");
  report_ = {};
  opt_ = decode_options(find_variant(name_), params.options, comp_.layout.quantize, report_.extra);
  report_.extra["kernel"] = !(opt_.simd && kSimdPieces) ? "scalar" : opt_.tests16 ? "simd" : "avx2";
  LayoutConfig layout = comp_.layout;
  layout.leaf = opt_.leaf;
  layout.framed_quant = opt_.framed_quant;
  layout.quant_obb = opt_.quant_obb;
  auto t0 = std::chrono::steady_clock::now();
  float theta = comp_.prims == PrimitiveSet::curves ? std::numeric_limits<float>::infinity() : params.theta;
  // Segments finer than the pieces would have fewer than one piece: n ≤ L.
  unsigned max_level = std::min<unsigned>(kMaxSubdivisionLevel, params.levels);
  BuilderConfig cfg;
  cfg.leaf_size = params.leaf_size;
  cfg.width = opt_.width;
  cfg.fill = opt_.fill;
  cfg.fill_leaf_cost = float(opt_.fill_cost);
  cfg.costs = opt_.costs;
  cfg.policy = comp_.policy;
  cfg.seed = params.seed;
  BuildTree tree;
  {
    // The references and the build primitives live only as long as they are
    // needed: the build's peak memory is part of what a variant costs.
    std::vector<BuildPrim> prims = make_build_prims(*curves, subdivide_curves(*curves, theta, max_level));
    report_.prim_gen_seconds = seconds_since(t0);

    auto t1 = std::chrono::steady_clock::now();
    tree = build_binned_sah(prims, *curves, cfg);
    report_.build_seconds = seconds_since(t1);
  }

  bvh_ = Bvh{};
  bvh8_ = Bvh8{};
  if (opt_.width == 8) finish_build(bvh8_, tree, curves, params.levels, layout);
  else finish_build(bvh_, tree, curves, params.levels, layout);
}

void BvhVariant::trace(std::span<const Ray> rays, std::span<Hit> hits) const {
  if (!trace_) throw Error(name_ + ": traced before it was built");
  trace_(*this, rays, hits, nullptr);
}

std::optional<TraversalCounters> BvhVariant::trace_counted(std::span<const Ray> rays, std::span<Hit> hits) const {
  if (!trace_counted_) throw Error(name_ + ": traced before it was built");
  TraversalCounters total;
  trace_counted_(*this, rays, hits, &total);
  return total;
}

}  // namespace hb

namespace hb {
namespace {

/// One option of the compositions: its declaration and the field of
/// BvhOptions its value sets (values refused before set() sees them).
struct BvhOptionRow {
  VariantOption option;
  bool quantized_only;
  void (*set)(BvhOptions&, const nlohmann::json&);
};

const std::vector<BvhOptionRow>& option_table() {
  using T = OptionType;
  using json = nlohmann::json;
  static const std::vector<BvhOptionRow> rows = {
      {{"kernel", T::string, "simd",
        "simd: SSE and AVX node tests and AVX piece tests (when built with AVX2), and the boxed leaves' tests "
        "in 16 AVX-512 lanes where the CPU has them and leaves hold more than 8 segments (chosen at run time, "
        "as Embree chooses its ISA); avx2: the same without AVX-512; scalar: the reference kernels. All give "
        "the same hits bit for bit",
        {"simd", "avx2", "scalar"}},
       false,
       [](BvhOptions& o, const json& v) {
         o.simd = v != "scalar";
         o.tests16 = v == "simd";
       }},
      {{"leaf", T::string, "refs",
        "refs: the paper's leaves, segment references only; boxes: our extension, every segment also gets an "
        "8-bit box in its leaf's frame (6 B), tested for all segments of a leaf at once before any curve is "
        "loaded; obbs: the same with an oriented box per segment (8-bit rotation, 16-bit bounds, 18 B); "
        "axis-obbs: the same box coded by the segment's axis alone (two 12-bit octahedral coordinates, the "
        "other rows derived from it; 16-bit bounds, 15 B)",
        {"refs", "boxes", "obbs", "axis-obbs"}},
       false,
       [](BvhOptions& o, const json& v) {
         o.leaf = v == "boxes"       ? LeafLayout::boxes
                  : v == "obbs"      ? LeafLayout::obbs
                  : v == "axis-obbs" ? LeafLayout::axis_obbs
                                     : LeafLayout::refs;
       }},
      {{"width", T::integer, 4,
        "children per inner node: 4, the paper's (AABB 128 B, OBB 224 B, quantized 56 B), or 8, our extension "
        "as Embree's BVH8 on AVX2 (256, 448 and 112 B; an OBB node of up to four children 224 B), with 8-wide "
        "AVX node tests",
        {4, 8}},
       false,
       [](BvhOptions& o, const json& v) { o.width = v.get<unsigned>(); }},
      {{"cull", T::string, "on",
        "on: a leaf's segment is skipped when the ray misses the box of its control points across the ray (a "
        "conservative cull, our extension); off: the paper's leaf test, the line pieces of every segment a leaf "
        "holds (leaf refs only). The same hits either way",
        {"on", "off"},
        /*later=*/true},
       false,
       [](BvhOptions& o, const json& v) { o.cull = v == "on"; }},
      {{"sah", T::string, "ours",
        "ours: SAH costs AABB node 1, OBB node 3, segment 6, oriented splits searched everywhere; embree: "
        "Embree's hair builder's, OBB node 5 and oriented splits only where the best world split costs more "
        "than 0.7 of a leaf (the paper states neither)",
        {"ours", "embree"},
        /*later=*/true},
       false,
       [](BvhOptions& o, const json& v) { o.costs = v == "embree" ? SahCosts::embree() : SahCosts{}; }},
      {{"fill", T::integer, 0,
        "0: the paper's builder, where a range of at most leaf_size primitives is a leaf, so nodes near the "
        "leaves use few of their slots; k (1-16): our extension, as Embree's hair builder, a node's children "
        "are split again while it has a free slot and one holds more than k primitives (smaller leaves under "
        "the same nodes, about the same bytes)",
        {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16},
        /*later=*/true},
       false,
       [](BvhOptions& o, const json& v) { o.fill = v.get<unsigned>(); }},
      {{"fill_cost", T::integer, 16,
        "with fill: what a leaf visit costs, in box tests of one primitive; a child that would fit a leaf is "
        "split only where its halves, each its box's area times (fill_cost + its primitives), cost less than it "
        "does; 0: split always, as Embree's hair builder (no effect without fill)",
        {0, 4, 8, 16, 32, 64},
        /*later=*/true},
       false,
       [](BvhOptions& o, const json& v) { o.fill_cost = v.get<unsigned>(); }},
      {{"obb_node", T::string, "full",
        "full: the paper's OBB node, an affine map per child (224 B; 448 B 8-wide, 224 B for up to four "
        "children); quantized: our extension, one rotation for all of a node's children (of the world's and "
        "theirs, the one in which their boxes have the least area) and their 8-bit boxes in it, coded as a "
        "framed quantized node's (120 B; 176 B 8-wide): the ray is rotated once a visit, not once a child",
        {"full", "quantized"},
        /*later=*/true},
       false,
       [](BvhOptions& o, const json& v) { o.quant_obb = v == "quantized"; }},
      {{"rays_in_turn", T::integer, 1,
        "1: a thread traces one ray at a time, as Embree's rtcIntersect1; k (2-8): our extension, k rays in "
        "turn, each taking one node visit and asking for its next node's lines while the others take theirs, "
        "so that one ray's wait on memory overlaps the others' work (simd and avx2 kernels). The same hits and "
        "counters",
        {1, 2, 3, 4, 5, 6, 7, 8},
        /*later=*/true},
       false,
       [](BvhOptions& o, const json& v) { o.rays_in_turn = v.get<unsigned>(); }},
      {{"quant_frame", T::string, "parent",
        "parent: the paper's quantized nodes (56 B; 112 B 8-wide), coded in the box their parent keeps for "
        "them, which traversal carries; own: our extension, each node also stores its grid's origin and step "
        "(24 B more, as Embree's quantized BVH8 nodes), so nothing is carried and children are coded in the "
        "union of their own boxes",
        {"parent", "own"}},
       true,
       [](BvhOptions& o, const json& v) { o.framed_quant = v == "own"; }},
  };
  return rows;
}

}  // namespace

BvhOptions decode_options(const VariantInfo& info, const nlohmann::json& options, bool quantized,
                          nlohmann::json& extra) {
  BvhOptions out;
  for (const BvhOptionRow& row : option_table()) {
    const std::string& key = row.option.key;
    if (row.quantized_only && !quantized) {
      if (options.contains(key)) throw Error(info.name + ": option " + key + ": only variants with quantized nodes take it");
      continue;
    }
    nlohmann::json value = option_value(info, options, key);  // refuses values outside the choices
    row.set(out, value);
    extra[key] = value;
  }
  if (out.rays_in_turn > 1 && !out.simd)
    throw Error(info.name + ": option rays_in_turn above 1 takes kernel \"simd\" or \"avx2\" (the scalar kernel is the "
                "reference, one ray at a time)");
  if (!out.cull && out.leaf != LeafLayout::refs)
    throw Error(info.name + ": option cull \"off\" takes leaf \"refs\" only (boxed leaves test their boxes instead)");
  return out;
}

std::vector<VariantOption> bvh_variant_options(bool quantized) {
  std::vector<VariantOption> out;
  for (const BvhOptionRow& row : option_table())
    if (quantized || !row.quantized_only) out.push_back(row.option);
  return out;
}

VariantInfo bvh_variant(std::string name, std::string paper_name, std::string description, Composition c) {
  bool uses_theta = c.prims == PrimitiveSet::segments;
  std::string n = name;
  return {std::move(name), std::move(paper_name), std::move(description), uses_theta,
          [c, n] { return std::make_unique<BvhVariant>(c, n); }, /*exact=*/true, bvh_variant_options(c.layout.quantize)};
}
}  // namespace hb

// Every variant against brute force, and the build invariants of each, on
// random hair and on small generated models, coherent and incoherent rays.
#include <gtest/gtest.h>

#include <tbb/parallel_for.h>
#include <xmmintrin.h>

#include <atomic>
#include <map>

#include "core/bvh/leaf_boxes.h"
#include "core/error.h"
#include "core/hair/generate.h"
#include "core/hair/load.h"
#include "core/intersect/brute_force.h"
#include "harness/agreement.h"
#include "harness/ray_sets.h"
#include "harness/trace_run.h"
#include "tests/core/bvh/bvh_invariants.h"
#include "tests/test_util.h"
#include "variants/bvh_variant.h"
#include "variants/registry.h"

#ifndef HB_SHARED_DIR
#define HB_SHARED_DIR "/work/shared"
#endif

namespace hb {
namespace {

struct Scene {
  std::string name;
  std::shared_ptr<const std::vector<Curve>> curves;
  std::vector<float> thetas;
  std::map<std::string, std::vector<Ray>> rays;
  std::map<std::string, std::vector<Hit>> truth;
};

Scene make_scene(const std::string& name) {
  Scene s;
  s.name = name;
  if (name == "random") {
    s.curves = std::make_shared<const std::vector<Curve>>(test::random_hair(1500, 41));
    s.thetas = {0.05f, 0.01f};
    s.rays["mixed"] = test::random_rays(3000, 43);
  } else {
    HairStyle style = parse_style(name);
    s.curves = std::make_shared<const std::vector<Curve>>(
        catmull_rom_curves(generate_hair(style, style == HairStyle::fur ? 400 : 80, 5)));
    s.thetas = style == HairStyle::fur ? std::vector<float>{0.15f, 0.075f} : std::vector<float>{0.05f, 0.015f};
    RaySetConfig rc;
    rc.width = rc.height = 48;
    s.rays["coherent"] = make_rays(*s.curves, RayKind::coherent, rc);
    s.rays["incoherent"] = make_rays(*s.curves, RayKind::incoherent, rc);
  }
  for (auto& [kind, rays] : s.rays) {
    s.truth[kind].resize(rays.size());
    brute_force_trace(*s.curves, rays, s.truth[kind], 3);
  }
  return s;
}

const Scene& scene(const std::string& name) {
  static std::map<std::string, Scene> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, make_scene(name)).first;
  return it->second;
}

struct Case {
  std::string variant, scene;
  std::string leaf = "refs";  ///< option "leaf": the paper's leaves, or boxed leaves (leaf_boxes.h)
  unsigned leaf_size = 4;
  unsigned width = 4;         ///< option "width": children per inner node
  std::string quant_frame = "parent";  ///< option "quant_frame" (quantized variants): "own" for framed nodes
  std::string cull = "on";    ///< option "cull": "off" tests every segment's pieces
  std::string sah = "ours";   ///< option "sah": "embree" for Embree's hair builder's costs
  unsigned fill = 0;          ///< option "fill": split children of more than this while slots are free
  unsigned fill_cost = 16;    ///< option "fill_cost" (with fill): 0 splits always
  std::string obb_node = "full";  ///< option "obb_node": "quantized" for quantized OBB nodes
  friend void PrintTo(const Case& c, std::ostream* os) {
    *os << c.variant << " on " << c.scene << " (leaf " << c.leaf << ", size " << c.leaf_size << ", width " << c.width
        << ", quant_frame " << c.quant_frame << ", cull " << c.cull << ", sah " << c.sah << ", fill " << c.fill << " cost " << c.fill_cost
        << ", obb_node " << c.obb_node << ")";
  }
};

/// The arrays of a finished hierarchy: invariants, memory figures, curve order.
template <int W>
void check_arrays(const BvhOf<W>& b, const BuildReport& r, const Scene& s, const std::vector<SegmentRef>& expected,
                  ObbPlacement obb, bool quantized, const Case& c, float theta) {
  EXPECT_TRUE(test::holds_invariants(b, expected, obb, quantized, c.leaf_size)) << c.variant << " θ " << theta;
  // Memory: categories are the arrays' allocations and sum to the total; the
  // paper's node sizes at width 4, twice the children's bytes at width 8.
  EXPECT_EQ(r.memory.aabb, b.aabb_nodes.capacity() * (W == 4 ? 128 : 256));
  // (An 8-wide hierarchy's OBB nodes of up to four children at the 4-wide size.)
  // (Or quantized OBB nodes, 120 B and 176 B, in place of both.)
  EXPECT_EQ(r.memory.obb, b.obb_nodes.capacity() * (W == 4 ? 224 : 448) + b.obb4_nodes.capacity() * 224 +
                              b.quant_obb_nodes.capacity() * (W == 4 ? 120 : 176));
  if (c.obb_node == "quantized") {
    EXPECT_TRUE(b.obb_nodes.empty() && b.obb4_nodes.empty());
    // (Woop's OBBs appear on every scene; inner-only ones need a tree of full levels.)
    if (obb == ObbPlacement::anywhere) { EXPECT_GT(b.quant_obb_nodes.size(), 0u) << c.variant << " θ " << theta; }
  } else {
    EXPECT_TRUE(b.quant_obb_nodes.empty());
  }
  if (W == 4) { EXPECT_TRUE(b.obb4_nodes.empty()); }
  // Woop's OBBs sit above leaves too, so an 8-wide one of more than a few
  // nodes has some of up to four children: the obb4 path is exercised
  // (unless filled: then only nodes of at most 4 primitives are).
  if (W == 8 && obb == ObbPlacement::anywhere && c.fill == 0 && c.obb_node == "full" &&
      b.obb_nodes.size() + b.obb4_nodes.size() > 8) {
    EXPECT_GT(b.obb4_nodes.size(), 0u) << c.variant << " θ " << theta;
  }
  EXPECT_EQ(r.memory.quant, b.quant_nodes.capacity() * (W == 4 ? 56 : 112) +
                                b.framed_quant_nodes.capacity() * (W == 4 ? 80 : 136));
  // Framed quantized nodes replace the paper's, all of them.
  EXPECT_TRUE(c.quant_frame == "own" ? b.quant_nodes.empty() : b.framed_quant_nodes.empty());
  EXPECT_EQ(r.memory.leaf, b.leaf_refs.capacity() * 8 + b.leaf_records.capacity());
  // The paper's leaves keep 64-bit references in their array, boxed ones
  // records of their codes and 32-bit references.
  EXPECT_TRUE(c.leaf == "refs" ? b.leaf_records.empty() : b.leaf_refs.empty());
  // Boxed leaves: the codes of each reference (6, 18 or 15 bytes) and the
  // reference (4), then the padding the 8-wide test reads.
  const unsigned code_bytes = c.leaf == "boxes" ? 6 : c.leaf == "obbs" ? 18 : c.leaf == "axis-obbs" ? 15 : 0;
  const size_t refs = b.leaf_ref_count();
  EXPECT_EQ(b.leaf_records.size(), code_bytes ? (code_bytes + 4) * refs + kLeafCodePadding : 0u);
  // The paper's references end in kLeafRefPadding copies of the last (none without leaves).
  if (c.leaf == "refs") {
    for (size_t i = refs; i < b.leaf_refs.size(); ++i) EXPECT_EQ(b.leaf_refs[i], b.leaf_refs[refs - 1]);
  }
  EXPECT_EQ(r.memory.curves, s.curves->size() * 64 + b.curve_ids.capacity() * 4);
  // The curves in leaf order: a permutation of the model's, first reached in
  // leaf order.
  ASSERT_EQ(b.curves->size(), s.curves->size());
  ASSERT_EQ(b.curve_ids.size(), s.curves->size());
  std::vector<bool> seen(s.curves->size(), false);
  for (size_t i = 0; i < b.curve_ids.size(); ++i) {
    ASSERT_LT(b.curve_ids[i], s.curves->size());
    EXPECT_FALSE(seen[b.curve_ids[i]]) << "curve " << b.curve_ids[i] << " stored twice";
    seen[b.curve_ids[i]] = true;
    EXPECT_EQ((*b.curves)[i].cp[0], (*s.curves)[b.curve_ids[i]].cp[0]);
    EXPECT_EQ((*b.curves)[i].cp[3], (*s.curves)[b.curve_ids[i]].cp[3]);
  }
  uint64_t next = 0, first = 0;
  for (NodeRef leaf : test::leaves_in_array_order(b)) {
    EXPECT_EQ(leaf.leaf_first(), first) << "the leaves' references are one run, leaf after leaf";
    first = leaf.leaf_first() + leaf.leaf_count();
    for (unsigned k = 0; k < leaf.leaf_count(); ++k) {
      const SegmentRef ref = b.leaf_ref(leaf, k);
      ASSERT_LE(ref.curve(), next) << "a curve stored before the leaves reach it";
      if (ref.curve() == next) ++next;
    }
  }
  EXPECT_EQ(first, b.leaf_ref_count());
  EXPECT_EQ(*r.aabb_nodes, b.aabb_nodes.size());
  EXPECT_EQ(*r.obb_nodes, b.obb_nodes.size() + b.obb4_nodes.size() + b.quant_obb_nodes.size());
  EXPECT_EQ(*r.quant_nodes, b.quant_nodes.size() + b.framed_quant_nodes.size());
}

class VariantTest : public ::testing::TestWithParam<Case> {};


TEST_P(VariantTest, EqualsBruteForceAndHoldsInvariants) {
  const Case& c = GetParam();
  const Scene& s = scene(c.scene);
  const VariantInfo& info = find_variant(c.variant);
  std::vector<float> thetas = info.uses_theta ? s.thetas : std::vector<float>{INFINITY};
  size_t hits = 0;
  for (float theta : thetas) {
    VariantParams p;
    p.theta = theta;
    p.leaf_size = c.leaf_size;
    p.options["leaf"] = c.leaf;
    p.options["width"] = c.width;
    if (c.quant_frame != "parent") p.options["quant_frame"] = c.quant_frame;
    p.options["cull"] = c.cull;
    p.options["sah"] = c.sah;
    if (c.fill) p.options["fill"] = c.fill, p.options["fill_cost"] = c.fill_cost;
    if (c.obb_node != "full") p.options["obb_node"] = c.obb_node;
    std::unique_ptr<Variant> v = info.make();
    v->build(s.curves, p);
    // The scalar reference kernels: the SIMD ones must give their hits bit for bit.
    VariantParams scalar_p = p;
    scalar_p.options["kernel"] = "scalar";
    std::unique_ptr<Variant> scalar = info.make();
    scalar->build(s.curves, scalar_p);
    // Leaves of more than 8 take the 16-lane tests where the CPU has them
    // (leaf_boxes16.h); the AVX2 kernels must give the same hits.
    std::unique_ptr<Variant> avx2;
    if (c.leaf != "refs" && c.leaf_size > 8) {
      VariantParams avx2_p = p;
      avx2_p.options["kernel"] = "avx2";
      avx2 = info.make();
      avx2->build(s.curves, avx2_p);
      if (kSimdPieces) { EXPECT_EQ(avx2->report().extra.value("leaf_test_lanes", 0), 8); }
    }
    // Rays traced three in turn (traverse_in_turn) make the same visits, so
    // give the same hits and counters (at the first θ: one more build).
    std::unique_ptr<Variant> in_turn;
    if (theta == thetas.front()) {
      VariantParams q = p;
      q.options["rays_in_turn"] = 3;
      in_turn = info.make();
      in_turn->build(s.curves, q);
      EXPECT_EQ(in_turn->report().bvh_hash, v->report().bvh_hash) << "rays_in_turn changed the build";
    }
    for (const auto& [kind, rays] : s.rays) {
      std::vector<Hit> got(rays.size()), counted(rays.size()), reference(rays.size());
      v->trace(rays, got);
      EXPECT_TRUE(test::same_hits(rays, s.truth.at(kind), got)) << c.variant << " θ " << theta << " " << kind;
      scalar->trace(rays, reference);
      EXPECT_TRUE(test::same_hits(rays, reference, got, 0.0f)) << "SIMD and scalar kernels differ, " << kind;
      size_t u_differs = 0;
      for (size_t i = 0; i < rays.size(); ++i) u_differs += got[i].valid() && got[i].u != reference[i].u;
      EXPECT_EQ(u_differs, 0u) << "SIMD and scalar kernels give different u, " << kind;
      if (avx2) {
        std::vector<Hit> eight(rays.size());
        avx2->trace(rays, eight);
        EXPECT_TRUE(test::same_hits(rays, eight, got, 0.0f)) << "16-lane and 8-lane leaf tests differ, " << kind;
      }
      std::vector<Hit> scalar_counted(rays.size());
      std::optional<TraversalCounters> counters = v->trace_counted(rays, counted);
      std::optional<TraversalCounters> scalar_counters = scalar->trace_counted(rays, scalar_counted);
      ASSERT_TRUE(counters.has_value() && scalar_counters.has_value());
      EXPECT_EQ(scalar_counters->visits_leaf, counters->visits_leaf);
      EXPECT_EQ(scalar_counters->piece_tests, counters->piece_tests) << "SIMD and scalar cull differently";
      EXPECT_EQ(scalar_counters->segment_loads, counters->segment_loads) << "SIMD and scalar box tests differ";
      EXPECT_LE(counters->segment_loads, counters->segment_tests);
      if (c.leaf == "refs") { EXPECT_EQ(counters->segment_loads, counters->segment_tests); }
      EXPECT_TRUE(test::same_hits(rays, got, counted, 0.0f)) << "counting kernel differs";
      if (in_turn) {
        std::vector<Hit> turn(rays.size(), Hit{0.5f, 7, 0.5f}), turn_counted(rays.size());
        in_turn->trace(rays, turn);
        EXPECT_TRUE(test::same_hits(rays, got, turn, 0.0f)) << "rays in turn give other hits, " << kind;
        std::optional<TraversalCounters> turn_counters = in_turn->trace_counted(rays, turn_counted);
        ASSERT_TRUE(turn_counters.has_value());
        EXPECT_TRUE(test::same_hits(rays, got, turn_counted, 0.0f)) << "rays in turn, counted, give other hits";
        EXPECT_EQ(test::counter_values(*counters), test::counter_values(*turn_counters))
            << "rays in turn make other visits, " << kind;
      }
      EXPECT_GT(counters->visits_leaf, 0u);
      EXPECT_LE(counters->visits_leaf * p.leaf_size, counters->segment_tests * p.leaf_size * p.leaf_size);
      // The hull cull (segment_cull.h) skips segments: at most 2^L pieces each,
      // and some pieces wherever a hit was found.
      EXPECT_LE(counters->piece_tests, counters->segment_loads << p.levels);
      // Without the cull every loaded segment's pieces are tested, one at least.
      if (c.cull == "off") { EXPECT_GE(counters->piece_tests, counters->segment_loads); }
      size_t kind_hits = 0;
      for (const Hit& h : got) kind_hits += h.valid();
      if (kind_hits) { EXPECT_GT(counters->piece_tests, 0u); }
      for (const Hit& h : got) hits += h.valid();
    }
    // Invariants, read off the arrays traversal reads.
    const auto* bv = dynamic_cast<const BvhVariant*>(v.get());
    ASSERT_NE(bv, nullptr);
    const BuildReport& r = v->report();
    std::vector<SegmentRef> expected = subdivide_curves(*s.curves, info.uses_theta ? theta : INFINITY);
    EXPECT_EQ(r.primitives, expected.size());
    ObbPlacement obb = ObbPlacement::never;
    if (c.variant.find("woop") == 0 || c.variant == "quant-anyobb-bt") obb = ObbPlacement::anywhere;
    if (c.variant == "quant-bt" || c.variant == "quant-b" || c.variant == "inner-obb-bt") obb = ObbPlacement::inner_only;
    bool quantized = c.variant.find("quant") == 0;
    ASSERT_EQ(bv->width(), c.width);
    if (c.leaf != "refs" && kSimdPieces) {
      const unsigned largest = c.width == 8 ? bv->bvh8().largest_leaf : bv->bvh().largest_leaf;
      EXPECT_EQ(r.extra.value("leaf_test_lanes", 0), have_leaf_tests16() && largest > 8 ? 16 : 8);
    }
    if (c.width == 8) {
      EXPECT_TRUE(bv->bvh().aabb_nodes.empty() && bv->bvh().leaf_ref_count() == 0) << "the 4-wide arrays stay empty";
      check_arrays(bv->bvh8(), r, s, expected, obb, quantized, c, theta);
    } else {
      EXPECT_TRUE(bv->bvh8().aabb_nodes.empty() && bv->bvh8().leaf_ref_count() == 0) << "the 8-wide arrays stay empty";
      check_arrays(bv->bvh(), r, s, expected, obb, quantized, c, theta);
    }
    EXPECT_EQ(r.memory.total(), r.memory.aabb + r.memory.obb + r.memory.quant + r.memory.leaf + r.memory.curves);
    if (obb == ObbPlacement::never) {
      EXPECT_EQ(*r.obb_nodes, 0u);
    }
    if (!quantized) {
      EXPECT_EQ(*r.quant_nodes, 0u);
    }
  }
  EXPECT_GT(hits, 0u) << "the scene must be hit at all for the comparison to mean something";
}

/// Every registered variant whose `exact` flag is as given, on every scene.
std::vector<Case> cases(bool exact, std::initializer_list<const char*> scenes, const char* leaf = "refs",
                        unsigned leaf_size = 4, unsigned width = 4) {
  std::vector<Case> out;
  for (const char* s : scenes)
    for (const VariantInfo& v : variant_registry())
      if (v.exact == exact) out.push_back({v.name, s, leaf, leaf_size, width});
  return out;
}

/// Of those, the variants with quantized nodes, with framed ones (quant_frame "own").
std::vector<Case> framed_cases(std::initializer_list<const char*> scenes, const char* leaf = "refs",
                               unsigned leaf_size = 4, unsigned width = 4) {
  std::vector<Case> out;
  for (Case c : cases(true, scenes, leaf, leaf_size, width)) {
    const auto& options = find_variant(c.variant).options;
    if (std::none_of(options.begin(), options.end(), [](const VariantOption& o) { return o.key == "quant_frame"; }))
      continue;
    c.quant_frame = "own";
    out.push_back(c);
  }
  return out;
}

std::string case_name(const ::testing::TestParamInfo<Case>& i) {
  std::string n = i.param.variant + "_" + i.param.scene;
  if (i.param.quant_frame != "parent") n += "_framed";
  if (i.param.leaf != "refs") n += "_" + i.param.leaf + std::to_string(i.param.leaf_size);
  if (i.param.width != 4) n += "_w" + std::to_string(i.param.width);
  if (i.param.cull != "on") n += "_nocull";
  if (i.param.sah != "ours") n += "_sah_" + i.param.sah;
  if (i.param.fill) n += "_fill" + std::to_string(i.param.fill) + "_cost" + std::to_string(i.param.fill_cost);
  if (i.param.obb_node != "full") n += "_qobb";
  std::replace(n.begin(), n.end(), '-', '_');
  return n;
}

INSTANTIATE_TEST_SUITE_P(OurVariants, VariantTest, ::testing::ValuesIn(cases(true, {"random", "wavy", "curly", "fur"})), case_name);
// Boxed leaves (leaf_boxes.h) at a full batch of eight, at two batches and at one segment.
INSTANTIATE_TEST_SUITE_P(BoxedLeaves, VariantTest, ::testing::ValuesIn(cases(true, {"random", "curly", "fur"}, "boxes", 8)), case_name);
INSTANTIATE_TEST_SUITE_P(BoxedLeaves16, VariantTest, ::testing::ValuesIn(cases(true, {"random", "wavy"}, "boxes", 16)), case_name);
INSTANTIATE_TEST_SUITE_P(BoxedLeaves1, VariantTest, ::testing::ValuesIn(cases(true, {"curly"}, "boxes", 1)), case_name);
INSTANTIATE_TEST_SUITE_P(OrientedLeaves, VariantTest, ::testing::ValuesIn(cases(true, {"random", "curly", "fur"}, "obbs", 8)), case_name);
INSTANTIATE_TEST_SUITE_P(OrientedLeaves16, VariantTest, ::testing::ValuesIn(cases(true, {"random", "wavy"}, "obbs", 16)), case_name);
INSTANTIATE_TEST_SUITE_P(OrientedLeaves3, VariantTest, ::testing::ValuesIn(cases(true, {"curly"}, "obbs", 3)), case_name);
INSTANTIATE_TEST_SUITE_P(AxisOrientedLeaves, VariantTest, ::testing::ValuesIn(cases(true, {"random", "curly", "fur"}, "axis-obbs", 8)), case_name);
INSTANTIATE_TEST_SUITE_P(AxisOrientedLeaves16, VariantTest, ::testing::ValuesIn(cases(true, {"wavy"}, "axis-obbs", 16)), case_name);
INSTANTIATE_TEST_SUITE_P(WideAxisOrientedLeaves, VariantTest, ::testing::ValuesIn(cases(true, {"random", "fur"}, "axis-obbs", 16, 8)), case_name);
// 8-wide nodes (option width), with each kind of leaf.
INSTANTIATE_TEST_SUITE_P(Wide, VariantTest, ::testing::ValuesIn(cases(true, {"random", "wavy", "curly", "fur"}, "refs", 4, 8)), case_name);
INSTANTIATE_TEST_SUITE_P(WideLeaf1, VariantTest, ::testing::ValuesIn(cases(true, {"curly"}, "refs", 1, 8)), case_name);
INSTANTIATE_TEST_SUITE_P(WideBoxedLeaves, VariantTest, ::testing::ValuesIn(cases(true, {"random", "fur"}, "boxes", 8, 8)), case_name);
INSTANTIATE_TEST_SUITE_P(WideOrientedLeaves, VariantTest, ::testing::ValuesIn(cases(true, {"random", "curly", "fur"}, "obbs", 16, 8)), case_name);
// The ablations' switches: the paper's leaf test without the hull cull, and Embree's SAH costs.
std::vector<Case> with(std::vector<Case> cs, const char* cull, const char* sah) {
  for (Case& c : cs) c.cull = cull, c.sah = sah;
  return cs;
}
INSTANTIATE_TEST_SUITE_P(NoCull, VariantTest, ::testing::ValuesIn(with(cases(true, {"random", "curly", "fur"}), "off", "ours")), case_name);
INSTANTIATE_TEST_SUITE_P(WideNoCull, VariantTest, ::testing::ValuesIn(with(cases(true, {"curly"}, "refs", 4, 8), "off", "ours")), case_name);
INSTANTIATE_TEST_SUITE_P(EmbreeSah, VariantTest, ::testing::ValuesIn(with(cases(true, {"random", "curly", "fur"}), "on", "embree")), case_name);
// Nodes filled down to small leaves (option fill), with the layouts the bench times.
std::vector<Case> filled(std::vector<Case> cs, unsigned fill, unsigned cost) {
  for (Case& c : cs) c.fill = fill, c.fill_cost = cost;
  return cs;
}
INSTANTIATE_TEST_SUITE_P(Filled, VariantTest, ::testing::ValuesIn(filled(cases(true, {"random", "curly"}), 1, 0)), case_name);
INSTANTIATE_TEST_SUITE_P(WideFilledAxis, VariantTest, ::testing::ValuesIn(filled(cases(true, {"random", "fur"}, "axis-obbs", 16, 8), 1, 16)), case_name);
// Quantized nodes with their own frames (option quant_frame "own"), with each kind of leaf and width.
INSTANTIATE_TEST_SUITE_P(FramedQuant, VariantTest, ::testing::ValuesIn(framed_cases({"random", "wavy", "curly", "fur"})), case_name);
INSTANTIATE_TEST_SUITE_P(FramedQuantBoxed, VariantTest, ::testing::ValuesIn(framed_cases({"random", "fur"}, "boxes", 8)), case_name);
INSTANTIATE_TEST_SUITE_P(WideFramedQuant, VariantTest, ::testing::ValuesIn(framed_cases({"random", "curly", "fur"}, "obbs", 16, 8)), case_name);
INSTANTIATE_TEST_SUITE_P(WideFramedQuantAxis, VariantTest, ::testing::ValuesIn(framed_cases({"curly", "fur"}, "axis-obbs", 16, 8)), case_name);
INSTANTIATE_TEST_SUITE_P(WideFramedQuantBoxed, VariantTest, ::testing::ValuesIn(framed_cases({"curly"}, "boxes", 8, 8)), case_name);
INSTANTIATE_TEST_SUITE_P(WideFramedQuantFilled, VariantTest, ::testing::ValuesIn(filled(framed_cases({"curly", "fur"}, "axis-obbs", 16, 8), 2, 16)), case_name);
// Quantized OBB nodes (option obb_node), 4- and 8-wide, with the paper's and with boxed leaves, filled too.
std::vector<Case> quant_obb(std::vector<Case> cs) {
  for (Case& c : cs) c.obb_node = "quantized";
  return cs;
}
INSTANTIATE_TEST_SUITE_P(QuantObb, VariantTest, ::testing::ValuesIn(quant_obb(cases(true, {"random", "wavy", "curly", "fur"}))), case_name);
INSTANTIATE_TEST_SUITE_P(WideQuantObbAxis, VariantTest, ::testing::ValuesIn(quant_obb(cases(true, {"random", "fur"}, "axis-obbs", 16, 8))), case_name);
INSTANTIATE_TEST_SUITE_P(WideQuantObbBoxed, VariantTest, ::testing::ValuesIn(quant_obb(cases(true, {"curly"}, "boxes", 8, 8))), case_name);
INSTANTIATE_TEST_SUITE_P(WideQuantObbFilled, VariantTest, ::testing::ValuesIn(quant_obb(filled(framed_cases({"curly", "fur"}, "axis-obbs", 16, 8), 1, 0))), case_name);

// Embree intersects its own ribbons, so its hits are compared by rate: on
// coherent rays hit/miss must agree for at least 99% of rays, and common hits
// must mostly name the same curve at nearly the same t. Incoherent rays start
// on a fibre, where Embree's own self-hit rule differs from ours (docs/embree.md).
class EmbreeTest : public ::testing::TestWithParam<Case> {};

TEST_P(EmbreeTest, AgreesWithBruteForceOnCoherentRays) {
  const Case& c = GetParam();
  // Denser scenes than the exact tests use; the reference is woop-b, whose
  // hits equal brute force's (VariantTest above).
  std::vector<Curve> curves;
  if (c.scene == "ratboy") {
    curves = catmull_rom_curves(load_model(HB_SHARED_DIR "/data/tressfx-ratboy/Ratboy_mohawk.tfx", {0.05f, 0, 1}));
  } else {
    HairStyle style = parse_style(c.scene);
    curves = catmull_rom_curves(generate_hair(style, style == HairStyle::fur ? 8000 : 1500, 9));
  }
  auto shared = std::make_shared<const std::vector<Curve>>(std::move(curves));
  RaySetConfig rc;
  rc.width = rc.height = 128;
  std::vector<Ray> rays = make_rays(*shared, RayKind::coherent, rc);
  std::vector<Hit> truth(rays.size()), hits(rays.size());
  std::unique_ptr<Variant> ref = find_variant("woop-b").make();
  ref->build(shared, VariantParams{});
  ref->trace(rays, truth);

  std::unique_ptr<Variant> v = find_variant(c.variant).make();
  v->build(shared, VariantParams{});
  const BuildReport& r = v->report();
  EXPECT_GT(r.memory.bvh_unsplit, 0u) << "the memory monitor saw Embree's BVH";
  EXPECT_EQ(r.memory.curves, shared->size() * 64);
  ASSERT_TRUE(r.aabb_nodes && r.obb_nodes && r.leaves) << "node counts from Embree's statistics output";
  EXPECT_GT(*r.leaves, 0u);
  EXPECT_GT(*r.aabb_nodes + *r.obb_nodes, 0u);
  EXPECT_FALSE(v->trace_counted(std::span<const Ray>(), std::span<Hit>()).has_value()) << "no counters: absent, not zero";
  const unsigned csr = _mm_getcsr();
  v->trace(rays, hits);
  // Embree's flush-to-zero stays inside its tiles: no thread keeps it for the
  // variants a sweep traces next.
  EXPECT_EQ(_mm_getcsr(), csr);
  std::atomic<bool> leaked{false};
  tbb::parallel_for(0, 4096, [&](int) { leaked = leaked || (_mm_getcsr() & (_MM_FLUSH_ZERO_ON | 0x40u)); });
  EXPECT_FALSE(leaked) << "a TBB thread kept Embree's FTZ/DAZ mode";
  Agreement g = compare_hits(truth, hits);
  EXPECT_GE(g.hit_miss_rate(), 0.99) << g.to_json().dump();
  // Where strands lie closer than their width (the TressFX mohawk), a ribbon
  // and a distance test may pick different ones of the overlapping strands:
  // these floors catch a wrong index mapping, not those.
  EXPECT_GE(g.curve_rate(), 0.6) << g.to_json().dump();
  EXPECT_GE(g.t_rate(), 0.8) << g.to_json().dump();
  EXPECT_GT(g.both_hit, 500u) << "the scene must be hit often for the rates to mean something";

  // 8-ray packets trace the same scene to (all but at most 0.1% of) the same hits.
  VariantParams packets;
  packets.options["packets"] = true;
  std::unique_ptr<Variant> pv = find_variant(c.variant).make();
  pv->build(shared, packets);
  std::vector<Hit> packet_hits(rays.size());
  pv->trace(rays, packet_hits);
  Agreement pg = compare_hits(hits, packet_hits);
  EXPECT_GE(pg.hit_miss_rate(), 0.999) << pg.to_json().dump();
  EXPECT_GE(pg.curve_rate(), 0.999) << pg.to_json().dump();
}

INSTANTIATE_TEST_SUITE_P(Embree, EmbreeTest, ::testing::ValuesIn(cases(false, {"wavy", "curly", "fur", "ratboy"})), case_name);

uint64_t hash_of(const std::string& variant, float theta, uint64_t seed = 1) {
  VariantParams p;
  p.theta = theta;
  p.seed = seed;
  std::unique_ptr<Variant> v = find_variant(variant).make();
  v->build(scene("curly").curves, p);
  return *v->report().bvh_hash;
}

TEST(Variants, ThetaInfinityBuildsTheTreeOfB) {
  EXPECT_EQ(hash_of("aabb-bt", INFINITY), hash_of("aabb-b", 0.01f));
  EXPECT_EQ(hash_of("woop-bt", INFINITY), hash_of("woop-b", 0.01f));
  EXPECT_EQ(hash_of("quant-bt", INFINITY), hash_of("quant-b", 0.01f));
  EXPECT_NE(hash_of("quant-bt", 0.015f), hash_of("quant-b", 0.015f)) << "θ must matter for Bθ";
}

TEST(Variants, SameSeedSameTreeOtherSeedOtherTree) {
  for (const char* v : {"woop-bt", "quant-bt"}) {
    EXPECT_EQ(hash_of(v, 0.025f, 3), hash_of(v, 0.025f, 3)) << v;
    EXPECT_NE(hash_of(v, 0.025f, 3), hash_of(v, 0.025f, 4)) << v << ": the seed drives hair-space frames";
  }
}

// The parallel build (subtrees of 4096+ primitives as tasks) must give the
// serial tree: the same bvh_hash and hits at any thread count.
TEST(Variants, SameTreeAndHitsAtAnyThreadCount) {
  auto curves = std::make_shared<const std::vector<Curve>>(catmull_rom_curves(generate_hair(HairStyle::curly, 400, 9)));
  RaySetConfig rc;
  rc.width = rc.height = 64;
  std::vector<Ray> rays = make_rays(*curves, RayKind::coherent, rc);
  for (const char* name : {"aabb-bt", "woop-bt", "quant-bt"}) {
    std::map<unsigned, std::pair<uint64_t, std::vector<Hit>>> by_threads;
    for (unsigned threads : {1u, 2u, 4u}) {
      with_threads(threads, [&] {
        VariantParams p;
        p.theta = 0.015f;
        std::unique_ptr<Variant> v = find_variant(name).make();
        v->build(curves, p);
        ASSERT_GT(v->report().primitives, 4096u * 4) << "too small to build in parallel";
        std::vector<Hit> hits(rays.size());
        v->trace(rays, hits);
        by_threads[threads] = {*v->report().bvh_hash, hits};
      });
    }
    for (unsigned t : {2u, 4u}) {
      EXPECT_EQ(by_threads[t].first, by_threads[1].first) << name << " at " << t << " threads";
      EXPECT_TRUE(test::same_hits(rays, by_threads[1].second, by_threads[t].second, 0.0f)) << name;
    }
  }
}

TEST(Variants, UnknownNameListsTheKnownOnes) {
  try {
    find_variant("quant-xyz");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("quant-bt"), std::string::npos) << e.what();
  }
}

TEST(Variants, BuildRefusesOptionValuesOutsideTheirChoices) {
  // What a sweep config refuses as it is read, a build refuses too (trace, demo, tests).
  const std::pair<const char*, nlohmann::json> bad[] = {
      {"width", 6}, {"width", "8"}, {"leaf", "cubes"}, {"kernel", "fast"}, {"quant_frame", "node"},
      {"cull", false}, {"sah", "pbrt"}};
  auto curves = std::make_shared<const std::vector<Curve>>(test::random_hair(50, 3));
  auto refused = [&](const char* variant, const char* key, const nlohmann::json& value) {
    VariantParams p;
    p.options[key] = value;
    std::unique_ptr<Variant> v = find_variant(variant).make();
    try {
      v->build(curves, p);
      ADD_FAILURE() << variant << ": " << key << " = " << value.dump() << " was accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("option ") + key), std::string::npos) << e.what();
    }
  };
  for (const char* variant : {"woop-b", "quant-b"})
    for (const auto& [key, value] : bad) refused(variant, key, value);
  // A variant without quantized nodes takes no quant_frame at all.
  refused("woop-b", "quant_frame", "own");
}

TEST(Variants, CullOffTestsMorePiecesOfTheSameTreeForTheSameHits) {
  const Scene& s = scene("fur");
  for (const char* name : {"aabb-b", "woop-bt", "quant-bt"}) {
    VariantParams on, off;
    on.theta = off.theta = 0.05f;
    off.options["cull"] = "off";
    std::unique_ptr<Variant> a = find_variant(name).make(), b = find_variant(name).make();
    a->build(s.curves, on);
    b->build(s.curves, off);
    EXPECT_EQ(*a->report().bvh_hash, *b->report().bvh_hash) << name << ": the cull is traversal's only";
    EXPECT_EQ(b->report().extra.at("cull"), "off");
    for (const auto& [kind, rays] : s.rays) {
      std::vector<Hit> ha(rays.size()), hb(rays.size());
      std::optional<TraversalCounters> ca = a->trace_counted(rays, ha), cb = b->trace_counted(rays, hb);
      EXPECT_TRUE(test::same_hits(rays, ha, hb, 0.0f)) << name << " " << kind;
      EXPECT_EQ(ca->segment_tests, cb->segment_tests) << name << " " << kind;
      EXPECT_GT(cb->piece_tests, ca->piece_tests) << name << " " << kind << ": the cull skipped nothing";
    }
  }
  // Boxed leaves test their boxes instead: no cull to turn off.
  VariantParams p;
  p.options["cull"] = "off";
  p.options["leaf"] = "boxes";
  EXPECT_THROW(find_variant("woop-b").make()->build(s.curves, p), Error);
}

TEST(Variants, EmbreeSahChangesOrientedBuildsOnly) {
  const Scene& s = scene("fur");
  auto hash = [&](const char* name, const char* sah) {
    VariantParams p;
    p.theta = 0.05f;
    p.options["sah"] = sah;
    std::unique_ptr<Variant> v = find_variant(name).make();
    v->build(s.curves, p);
    return std::make_pair(*v->report().bvh_hash, *v->report().obb_nodes);
  };
  // AABB hierarchies search no oriented splits and keep no OBBs: the OBB cost and the gate do not reach them.
  EXPECT_EQ(hash("aabb-bt", "ours"), hash("aabb-bt", "embree"));
  for (const char* name : {"woop-b", "woop-bt", "quant-bt"}) {
    auto [ours, ours_obbs] = hash(name, "ours");
    auto [embree, embree_obbs] = hash(name, "embree");
    EXPECT_NE(ours, embree) << name;
    // A dearer OBB node, searched less often: fewer of them.
    EXPECT_LT(embree_obbs, ours_obbs) << name;
  }
}

// Four straight hairs stacked along a ray, in one leaf, the nearest stored
// second: a boxed leaf tests them in its order, and the hit on the nearest
// culls the two stored after it, which lie behind it (the first is tested
// before any hit is known).
TEST(Variants, AHitInABoxedLeafCullsTheSegmentsBehindIt) {
  auto curves = std::make_shared<std::vector<Curve>>();
  for (float z : {2.0f, 0.0f, 4.0f, 6.0f}) {
    Curve c;
    for (int k = 0; k < 4; ++k) c.cp[k] = Vec4f({-1.0f + 2.0f * float(k) / 3.0f, 0.0f, z}, 0.05f);
    curves->push_back(c);
  }
  const std::vector<Ray> rays = {{{0.1f, 0.01f, -5.0f}, {0.0f, 0.0f, 1.0f}}};
  for (const char* leaf : {"boxes", "obbs", "axis-obbs"})
    for (unsigned width : {4u, 8u}) {
      VariantParams p;
      p.leaf_size = 16;
      p.options["leaf"] = leaf;
      p.options["width"] = width;
      std::unique_ptr<Variant> v = find_variant("woop-b").make();
      v->build(curves, p);
      std::vector<Hit> hits(1);
      const std::optional<TraversalCounters> c = v->trace_counted(rays, hits);
      ASSERT_TRUE(c.has_value());
      EXPECT_EQ(hits[0].curve, 1u) << leaf << " " << width;
      EXPECT_NEAR(hits[0].t, 5.0f, 0.05f) << leaf << " " << width;
      EXPECT_EQ(c->visits_leaf, 1u) << leaf << " " << width << ": the hairs must share a leaf for this test";
      EXPECT_EQ(c->segment_tests, 4u) << leaf << " " << width;
      EXPECT_EQ(c->segment_loads, 2u) << leaf << " " << width;
    }
}

TEST(Variants, HybridPoliciesReallyUseOrientedBoxes) {
  VariantParams p;
  p.theta = 0.015f;
  for (const char* name : {"woop-b", "woop-bt", "quant-bt"}) {
    std::unique_ptr<Variant> v = find_variant(name).make();
    v->build(scene("fur").curves, p);
    EXPECT_GT(*v->report().obb_nodes, 0u) << name;
  }
  std::unique_ptr<Variant> q = find_variant("quant-bt").make();
  q->build(scene("curly").curves, p);
  EXPECT_GT(*q->report().quant_nodes, 0u);
}

}  // namespace
}  // namespace hb

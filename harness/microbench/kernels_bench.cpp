// Google Benchmark microbenchmarks of the kernels and the builder, scalar
// reference against SIMD: each node test at both widths, the piece test, one
// full traversal per variant on a mid-size model (also with boxed and
// oriented leaf boxes, and 8-wide) and each build; the boxed-leaf tests. Built by the bench preset
// (HAIRBENCH_MICROBENCH); scripts/microbench runs it into results/bench/.
#include <benchmark/benchmark.h>

#include <cstring>
#include <memory>

#include "core/bvh/layout/aabb_node.h"
#include "core/bvh/layout/obb_node.h"
#include "core/bvh/layout/quant_node.h"
#include "core/bvh/leaf_boxes.h"
#include "core/hair/generate.h"
#include "core/intersect/line_pieces_simd.h"
#include "core/math/random.h"
#include "harness/ray_sets.h"
#include "variants/registry.h"

namespace hb {
namespace {

/// Rays from a unit cube's surroundings through it, and W boxes inside it.
template <int W>
struct NodeScene {
  std::vector<RayPrecomp> rays;
  AABBNode<W> aabb{};
  OBBNode<W> obb{};
  QuantNode<W> quant{};
  FramedQuantNode<W> framed{};  ///< quant's codes on the grid of `frame`
  Box3f frame{{0, 0, 0}, {1, 1, 1}};
  NodeScene() {
    Rng rng(7, 1);
    for (int i = 0; i < 1024; ++i) {
      Vec3f o{rng.uniform(-1, 2), rng.uniform(-1, 2), -2};
      Vec3f target{rng.uniform(0, 1), rng.uniform(0, 1), rng.uniform(0, 1)};
      rays.emplace_back(Ray{o, target - o});
    }
    for (int c = 0; c < W; ++c) {
      Vec3f lo{rng.uniform(0, 0.5f), rng.uniform(0, 0.5f), rng.uniform(0, 0.5f)};
      aabb.set_box(c, {lo, lo + Vec3f{0.4f, 0.4f, 0.4f}});
      aabb.child[c] = obb.child[c] = quant.child[c] = NodeRef::leaf(uint64_t(c) * 4, 4);
      for (int k = 0; k < 3; ++k)
        for (int col = 0; col < 4; ++col) obb.m[k][col][c] = (k == col ? 2.0f : 0.1f * float(col)) + 0.01f * float(c);
      quant.lower_x[c] = quant.lower_y[c] = quant.lower_z[c] = uint8_t(20 * c * 4 / W);
      quant.upper_x[c] = quant.upper_y[c] = quant.upper_z[c] = uint8_t(120 + 30 * c * 4 / W);
    }
    framed.q = quant;
    for (int a = 0; a < 3; ++a)
      framed.start[a] = frame.lower[a], framed.step[a] = framed_step(frame.lower[a], frame.upper[a]);
  }
};
template <int W>
const NodeScene<W>& node_scene() {
  static const NodeScene<W> s;
  return s;
}

template <int W, class F>
void run_node(benchmark::State& state, F test) {
  const NodeScene<W>& s = node_scene<W>();
  size_t i = 0;
  for (auto _ : state) {
    const auto h = test(s, s.rays[i++ & 1023]);
    benchmark::DoNotOptimize(h);
  }
  state.SetItemsProcessed(int64_t(state.iterations()));
}

template <int W, bool Simd>
void BM_AabbNode(benchmark::State& state) {
  run_node<W>(state, [](const NodeScene<W>& s, const RayPrecomp& r) {
    return Simd ? intersect_children_simd(s.aabb, r, 1e30f) : intersect_children_scalar(s.aabb, r, 1e30f);
  });
}
template <int W, bool Simd>
void BM_ObbNode(benchmark::State& state) {
  run_node<W>(state, [](const NodeScene<W>& s, const RayPrecomp& r) {
    return Simd ? intersect_children_simd(s.obb, r, 1e30f) : intersect_children_scalar(s.obb, r, 1e30f);
  });
}
template <int W, bool Simd>
void BM_QuantNode(benchmark::State& state) {
  run_node<W>(state, [](const NodeScene<W>& s, const RayPrecomp& r) {
    DecodedBoxes<W> boxes;
    return Simd ? intersect_children_simd(s.quant, s.frame, r, 1e30f, boxes)
                : intersect_children_scalar(s.quant, s.frame, r, 1e30f, boxes);
  });
}
template <int W, bool Simd>
void BM_FramedQuantNode(benchmark::State& state) {
  run_node<W>(state, [](const NodeScene<W>& s, const RayPrecomp& r) {
    DecodedBoxes<W> boxes;
    return Simd ? intersect_children_simd(s.framed, r, 1e30f, boxes)
                : intersect_children_scalar(s.framed, r, 1e30f, boxes);
  });
}
BENCHMARK(BM_AabbNode<4, false>)->Name("node/aabb4/scalar");
BENCHMARK(BM_AabbNode<4, true>)->Name("node/aabb4/simd");
BENCHMARK(BM_ObbNode<4, false>)->Name("node/obb4/scalar");
BENCHMARK(BM_ObbNode<4, true>)->Name("node/obb4/simd");
BENCHMARK(BM_QuantNode<4, false>)->Name("node/quant4/scalar");
BENCHMARK(BM_QuantNode<4, true>)->Name("node/quant4/simd");
BENCHMARK(BM_FramedQuantNode<4, false>)->Name("node/quant-framed4/scalar");
BENCHMARK(BM_FramedQuantNode<4, true>)->Name("node/quant-framed4/simd");
BENCHMARK(BM_AabbNode<8, false>)->Name("node/aabb8/scalar");
BENCHMARK(BM_AabbNode<8, true>)->Name("node/aabb8/simd");
BENCHMARK(BM_ObbNode<8, false>)->Name("node/obb8/scalar");
BENCHMARK(BM_ObbNode<8, true>)->Name("node/obb8/simd");
BENCHMARK(BM_QuantNode<8, false>)->Name("node/quant8/scalar");
BENCHMARK(BM_QuantNode<8, true>)->Name("node/quant8/simd");
BENCHMARK(BM_FramedQuantNode<8, false>)->Name("node/quant-framed8/scalar");
BENCHMARK(BM_FramedQuantNode<8, true>)->Name("node/quant-framed8/simd");

/// A leaf test `test(ray) -> mask` of n segments against rays through the
/// grid, in the frames of layout Leaf (LeafRay).
template <LeafLayout Leaf, class F>
void run_leaf(benchmark::State& state, Rng& rng, unsigned n, F test) {
  std::vector<LeafRay> rays;
  for (int i = 0; i < 1024; ++i) {
    Vec3f o{rng.uniform(0, 255), rng.uniform(0, 255), -300}, d = Vec3f{rng.uniform(0, 255), rng.uniform(0, 255), 255} - o;
    if (Leaf == LeafLayout::obbs) rays.push_back({{o.x, o.y, o.z}, {d.x, d.y, d.z}});
    else rays.push_back({{o.x, o.y, o.z}, {1 / d.x, 1 / d.y, 1 / d.z}});
  }
  size_t i = 0;
  for (auto _ : state) {
    unsigned m = test(rays[i++ & 1023]);
    benchmark::DoNotOptimize(m);
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * n);
}

/// A boxed leaf of 16 segments (leaf_boxes.h): boxes of 40 codes a side
/// spread over the grid, rays through the grid.
template <bool Simd>
void BM_LeafBoxes16(benchmark::State& state) {
  constexpr unsigned n = 16;
  Rng rng(5, 1);
  uint8_t q[6 * n + kLeafCodePadding] = {};
  for (unsigned k = 0; k < n; ++k)
    for (int a = 0; a < 3; ++a) {
      q[a * n + k] = uint8_t(rng.below(200));
      q[(3 + a) * n + k] = uint8_t(q[a * n + k] + 40);
    }
  run_leaf<LeafLayout::boxes>(state, rng, n, [&](const LeafRay& l) {
    return Simd ? leaf_box_mask(q, n, l, 0.0f, 1e30f) : leaf_box_mask_scalar(q, n, l, 0.0f, 1e30f);
  });
}
BENCHMARK(BM_LeafBoxes16<false>)->Name("leaf/boxes16/scalar");
BENCHMARK(BM_LeafBoxes16<true>)->Name("leaf/boxes16/simd");

/// An oriented-box leaf of 16 segments: random rotations, bounds of 40 grid
/// units a side, the rays of the boxed leaf.
template <bool Simd>
void BM_LeafObbs16(benchmark::State& state) {
  constexpr unsigned n = 16;
  Rng rng(6, 1);
  uint8_t q[leaf_code_bytes(LeafLayout::obbs) * n + kLeafCodePadding] = {};
  for (unsigned i = 0; i < kObbRotationBytes * n; ++i) q[i] = uint8_t(int8_t(rng.uniform(-127, 127)));
  for (unsigned k = 0; k < n; ++k)
    for (unsigned row = 0; row < 3; ++row) {
      const int16_t lo = int16_t(rng.uniform(0, 200) * kObbBoundScale), hi = int16_t(lo + 40 * kObbBoundScale);
      std::memcpy(q + kObbRotationBytes * n + 2 * (row * n + k), &lo, 2);
      std::memcpy(q + kObbRotationBytes * n + 2 * ((3 + row) * n + k), &hi, 2);
    }
  run_leaf<LeafLayout::obbs>(state, rng, n, [&](const LeafRay& l) {
    return Simd ? leaf_obb_mask(q, n, l, 0.0f, 1e30f) : leaf_obb_mask_scalar(q, n, l, 0.0f, 1e30f);
  });
}
BENCHMARK(BM_LeafObbs16<false>)->Name("leaf/obbs16/scalar");
BENCHMARK(BM_LeafObbs16<true>)->Name("leaf/obbs16/simd");

/// The 8 pieces of a whole curve (L = 3) against rays that pass near it.
template <bool Simd>
void BM_Pieces(benchmark::State& state) {
  Curve c{{Vec4f{0, 0, 0, 0.05f}, Vec4f{0.3f, 0.4f, 0, 0.05f}, Vec4f{0.6f, -0.2f, 0.1f, 0.04f}, Vec4f{1, 0.1f, 0, 0.03f}}};
  Rng rng(3, 1);
  std::vector<RayPrecomp> rays;
  for (int i = 0; i < 1024; ++i) rays.emplace_back(Ray{{rng.uniform(0, 1), rng.uniform(-0.3f, 0.5f), -5}, {0, 0, 1}});
  size_t i = 0;
  for (auto _ : state) {
    Hit h;
    const RayPrecomp& r = rays[i++ & 1023];
    unsigned n = Simd ? intersect_segment_simd(r, c, SegmentRef::make(0, 0, 0), 3, h)
                      : intersect_segment(r, c, SegmentRef::make(0, 0, 0), 3, h);
    benchmark::DoNotOptimize(h);
    benchmark::DoNotOptimize(n);
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * 8);
}
BENCHMARK(BM_Pieces<false>)->Name("pieces/curve8/scalar");
BENCHMARK(BM_Pieces<true>)->Name("pieces/curve8/simd");

/// A mid-size model: 1000 curly strands (22,000 curves), 256² coherent rays.
struct ModelScene {
  std::shared_ptr<const std::vector<Curve>> curves;
  std::vector<Ray> rays;
  ModelScene() {
    curves = std::make_shared<const std::vector<Curve>>(catmull_rom_curves(generate_hair(HairStyle::curly, 1000, 1)));
    RaySetConfig rc;
    rc.width = rc.height = 256;
    rays = make_rays(*curves, RayKind::coherent, rc);
  }
};
const ModelScene& model_scene() {
  static const ModelScene s;
  return s;
}

/// `leaf`: the leaf layout option ("refs", the paper's; or "boxes" / "obbs" at leaf size 16);
/// `width`: children per inner node.
VariantParams params(const std::string& variant, const std::string& kernel, const std::string& leaf = "refs",
                     unsigned width = 4, const std::string& quant_frame = "") {
  VariantParams p;
  if (find_variant(variant).uses_theta) p.theta = 0.025f;
  if (!kernel.empty()) p.options["kernel"] = kernel;
  if (leaf != "refs") p.options["leaf"] = leaf, p.leaf_size = 16;
  if (width != 4) p.options["width"] = width;
  if (!quant_frame.empty()) p.options["quant_frame"] = quant_frame;
  return p;
}

void BM_Trace(benchmark::State& state, std::string variant, std::string kernel, std::string leaf, unsigned width,
              std::string quant_frame) {
  const ModelScene& s = model_scene();
  std::unique_ptr<Variant> v = find_variant(variant).make();
  v->build(s.curves, params(variant, kernel, leaf, width, quant_frame));
  std::vector<Hit> hits(s.rays.size());
  for (auto _ : state) v->trace(s.rays, hits);
  state.SetItemsProcessed(int64_t(state.iterations() * s.rays.size()));
  state.counters["MRPS"] = benchmark::Counter(double(state.iterations() * s.rays.size()) * 1e-6, benchmark::Counter::kIsRate);
}

void BM_Build(benchmark::State& state, std::string variant) {
  const ModelScene& s = model_scene();
  uint64_t prims = 0;
  for (auto _ : state) {
    std::unique_ptr<Variant> v = find_variant(variant).make();
    v->build(s.curves, params(variant, ""));
    prims = v->report().primitives;
  }
  state.SetItemsProcessed(int64_t(state.iterations() * prims));
}

int register_model_benchmarks() {
  for (const char* v : {"aabb-b", "woop-b", "aabb-bt", "woop-bt", "quant-bt", "embree"}) {
    bool ours = std::string(v) != "embree";
    if (!ours) {
      benchmark::RegisterBenchmark((std::string("trace/") + v).c_str(), BM_Trace, v, "", "refs", 4u, "")
          ->Unit(benchmark::kMillisecond)->UseRealTime();
    } else {
      for (const char* kernel : {"simd", "scalar"})
        benchmark::RegisterBenchmark((std::string("trace/") + v + "/" + kernel).c_str(), BM_Trace, v, kernel, "refs", 4u, "")
            ->Unit(benchmark::kMillisecond)->UseRealTime();
      // Leaves of up to 16 segments with boxed and with oriented leaf boxes
      // (option leaf), and the latter also 8-wide (option width).
      for (const char* leaf : {"boxes", "obbs"})
        benchmark::RegisterBenchmark((std::string("trace/") + v + "-" + leaf + "16/simd").c_str(), BM_Trace, v, "",
                                     leaf, 4u, "")
            ->Unit(benchmark::kMillisecond)->UseRealTime();
      benchmark::RegisterBenchmark((std::string("trace/") + v + "-w8-obbs16/simd").c_str(), BM_Trace, v, "", "obbs", 8u,
                                   "")
          ->Unit(benchmark::kMillisecond)->UseRealTime();
      // Quant(Bθ) so with quantized nodes that keep their own frame (option quant_frame).
      if (std::string(v) == "quant-bt")
        benchmark::RegisterBenchmark("trace/quant-bt-w8-obbs16-framed/simd", BM_Trace, v, "", "obbs", 8u, "own")
            ->Unit(benchmark::kMillisecond)->UseRealTime();
    }
    benchmark::RegisterBenchmark((std::string("build/") + v).c_str(), BM_Build, v)
        ->Unit(benchmark::kMillisecond)->UseRealTime();
  }
  return 0;
}
const int registered = register_model_benchmarks();

}  // namespace
}  // namespace hb

BENCHMARK_MAIN();

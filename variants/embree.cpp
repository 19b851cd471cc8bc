// embree, embree-compact: Intel Embree 3's own curve BVH (the hybrid AABB/OBB
// hierarchy of Woop et al. 2014 that Woop(B) reproduces) as the real-world
// baseline, on the same curves, rays and threads as ours.
//
// The curves go in as RTC_GEOMETRY_TYPE_FLAT_BEZIER_CURVE with tessellation
// rate 2^L, the closest Embree geometry to the paper's line-piece test: a
// ray-facing ribbon of 2^L quads per curve. Its hits are not ours bit for bit
// (a quad versus a distance test, see docs/embree.md), so `hairbench
// validate` and the tests measure the agreement instead of asserting equality.
#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <xmmintrin.h>
#include <pmmintrin.h>

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <new>
#include <sstream>

#include "core/bvh/huge_pages.h"
#include "core/error.h"
#include "variants/embree.h"
#include "variants/registry.h"

namespace hb {

namespace {

/// The accels Embree 3.13 accepts for hair_accel (plus "default": Embree's choice for the ISA).
const char* const kHairAccels[] = {"default", "bvh4obb.virtualcurve4v", "bvh4obb.virtualcurve4i",
                                   "bvh4obb.virtualcurve8i", "bvh8obb.virtualcurve8v"};

/// Runs f with file descriptor 1 redirected to a temporary file; returns what was written.
std::string capture_stdout(const std::function<void()>& f) {
  std::fflush(stdout);
  std::cout.flush();
  FILE* tmp = std::tmpfile();
  int saved = tmp ? ::dup(1) : -1;
  if (saved < 0) {
    if (tmp) std::fclose(tmp);
    f();
    return {};
  }
  ::dup2(::fileno(tmp), 1);
  f();
  std::fflush(stdout);
  std::cout.flush();
  ::dup2(saved, 1);
  ::close(saved);
  std::string out;
  std::rewind(tmp);
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, tmp)) > 0;) out.append(buf, n);
  std::fclose(tmp);
  return out;
}

/// The options both Embree variants accept (trace's --hair-accel, --max-isa, --packets).
std::vector<VariantOption> embree_options() {
  std::vector<nlohmann::json> accels(std::begin(kHairAccels), std::end(kHairAccels));
  std::string accel_list;
  for (size_t i = 1; i < accels.size(); ++i)
    accel_list += (i == 1 ? "" : (i + 1 == accels.size() ? " or " : ", ")) + accels[i].get<std::string>();
  return {{"hair_accel", OptionType::string, "default",
           "Embree's hair BVH: default (its choice for the ISA), " + accel_list, accels},
          {"max_isa", OptionType::string, "", "cap Embree's ISA (sse2, sse4.2, avx, avx2, avx512); empty = the best"},
          {"packets", OptionType::boolean, false, "trace 8-ray packets (rtcIntersect8) instead of single rays"}};
}

const VariantInfo& embree_info(bool compact) { return find_variant(compact ? "embree-compact" : "embree"); }

class EmbreeVariant final : public Variant {
 public:
  explicit EmbreeVariant(bool compact) : compact_(compact) {}
  ~EmbreeVariant() override { release(); }

  void build(std::shared_ptr<const std::vector<Curve>> curves, const VariantParams& params) override {
    release();
    report_ = {};
    const VariantInfo& info = embree_info(compact_);
    // option_value refuses an accel outside kHairAccels, the option's choices.
    std::string accel = option_value(info, params.options, "hair_accel").get<std::string>();
    std::string max_isa = option_value(info, params.options, "max_isa").get<std::string>();
    packets_ = option_value(info, params.options, "packets").get<bool>();
    // verbose=2 makes Embree print its BVH statistics at commit (node counts
    // by type): the only place its API gives them. We capture that output.
    std::string config = "threads=0,verbose=2";  // threads=0: Embree's TBB build follows the caller
    if (accel != "default") config += ",hair_accel=" + accel;
    if (!max_isa.empty()) config += ",max_isa=" + max_isa;
    capture_stdout([&] { device_ = rtcNewDevice(config.c_str()); });
    if (!device_) throw Error("embree: rtcNewDevice(\"" + config + "\") failed: " + error_string(rtcGetDeviceError(nullptr)));
    rtcSetDeviceMemoryMonitorFunction(device_, &EmbreeVariant::monitor, this);

    // Shared float4 vertex buffer: our curves are 4 control points each.
    // Embree may read 16 bytes past the last element: one spare curve.
    auto t0 = std::chrono::steady_clock::now();
    const size_t n = curves->size();
    vertices_.assign(curves->begin(), curves->end());
    vertices_.push_back(Curve{});
    indices_.resize(n);
    for (size_t i = 0; i < n; ++i) indices_[i] = uint32_t(4 * i);
    // Embree puts its BVH on huge pages whatever its "hugepages" setting; the
    // curves and indices its leaves read are ours, so they get what ours get.
    use_huge_pages(vertices_);
    use_huge_pages(indices_);
    report_.prim_gen_seconds = seconds_since(t0);

    scene_ = rtcNewScene(device_);
    if (compact_) rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_COMPACT);
    RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_FLAT_BEZIER_CURVE);
    rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, vertices_.data(), 0,
                               sizeof(Vec4f), 4 * n);
    rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT, indices_.data(), 0,
                               sizeof(uint32_t), n);
    rtcSetGeometryTessellationRate(geom, float(1u << params.levels));
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene_, geom);
    rtcReleaseGeometry(geom);

    bytes_ = 0;
    auto t1 = std::chrono::steady_clock::now();
    std::string log = capture_stdout([&] { rtcCommitScene(scene_); });
    report_.build_seconds = seconds_since(t1);
    parse_statistics(log);
    RTCError err = rtcGetDeviceError(device_);
    if (err == RTC_ERROR_OUT_OF_MEMORY) throw std::bad_alloc();  // the caller names what ran out
    if (err != RTC_ERROR_NONE) throw Error("embree: rtcCommitScene failed: " + error_string(err));

    report_.primitives = n;
    report_.memory.bvh_unsplit = uint64_t(std::max<int64_t>(0, bytes_.load()));
    report_.memory.curves = n * sizeof(Curve);
    report_.memory.leaf = n * sizeof(uint32_t);  // the index buffer Embree's leaves read
    report_.extra.update(nlohmann::json{{"hair_accel", accel},
                     {"compact", compact_},
                     {"packets", packets_},
                     {"max_isa", max_isa.empty() ? "default" : max_isa},
                     {"embree_version", RTC_VERSION_STRING},
                     {"tessellation_rate", 1u << params.levels}});
  }

  void trace(std::span<const Ray> rays, std::span<Hit> hits) const override {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, rays.size(), kTileRays), [&](const tbb::blocked_range<size_t>& r) {
      // Embree asks for flush-to-zero and denormals-are-zero in tracing
      // threads. The thread's own mode comes back when the tile is done:
      // TBB workers (and the calling thread) go on to trace other variants
      // in the same sweep, which must not inherit Embree's floating point.
      struct MxcsrScope {
        unsigned saved = _mm_getcsr();
        ~MxcsrScope() { _mm_setcsr(saved); }
      } mxcsr;
      _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
      _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
      RTCIntersectContext ctx;
      rtcInitIntersectContext(&ctx);
      if (packets_) {
        // Eight consecutive rays: one row of an 8×8 tile of coherent rays.
        for (size_t i = r.begin(); i < r.end(); i += 8) intersect8(ctx, rays, hits, i, std::min<size_t>(8, r.end() - i));
      } else {
        for (size_t i = r.begin(); i != r.end(); ++i) hits[i] = intersect(ctx, rays[i]);
      }
    });
  }

  /// Debian's Embree keeps no traversal counters: absent, never zero.
  std::optional<TraversalCounters> trace_counted(std::span<const Ray> rays, std::span<Hit> hits) const override {
    trace(rays, hits);
    return std::nullopt;
  }

  const BuildReport& report() const override { return report_; }

 private:
  bool compact_;
  bool packets_ = false;  ///< trace with rtcIntersect8 (option "packets")
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  std::vector<Curve> vertices_;  ///< our curves, copied with one spare for Embree's overreads
  std::vector<uint32_t> indices_;
  std::atomic<int64_t> bytes_{0};
  BuildReport report_;


  /// Node counts and the BVH's name from Embree's statistics lines, e.g.
  ///   "finished BVH8<curve8v> : ..."
  ///   "  getAABBNodes     : sah = ..., #nodes =      67 (...)"  (axis aligned)
  ///   "  ungetAABBNodes   : sah = ..., #nodes =       6 (...)"  (oriented)
  ///   "  leaves           : sah = ..., #nodes =     294 (...)"
  /// Missing lines leave the counts absent.
  void parse_statistics(const std::string& log) {
    std::istringstream in(log);
    for (std::string line; std::getline(in, line);) {
      auto count = [&]() -> std::optional<uint64_t> {
        size_t at = line.find("#nodes =");
        if (at == std::string::npos) return std::nullopt;
        return std::strtoull(line.c_str() + at + 8, nullptr, 10);
      };
      std::string key;
      std::istringstream(line) >> key;
      if (key == "finished") {
        std::istringstream(line) >> key >> key;
        report_.extra["embree_bvh"] = key;
      } else if (key == "getAABBNodes") {
        report_.aabb_nodes = count();
      } else if (key == "ungetAABBNodes") {
        report_.obb_nodes = count();
      } else if (key == "leaves") {
        report_.leaves = count();
      }
    }
  }

  static bool monitor(void* self, ssize_t bytes, bool /*post*/) {
    static_cast<EmbreeVariant*>(self)->bytes_ += bytes;
    return true;
  }
  /// rtcGetDeviceError clears the error it returns: read it once, then name it.
  static std::string error_string(RTCError e) {
    switch (e) {
      case RTC_ERROR_NONE: return "no error";
      case RTC_ERROR_INVALID_ARGUMENT: return "invalid argument";
      case RTC_ERROR_INVALID_OPERATION: return "invalid operation";
      case RTC_ERROR_OUT_OF_MEMORY: return "out of memory";
      case RTC_ERROR_UNSUPPORTED_CPU: return "unsupported CPU";
      case RTC_ERROR_CANCELLED: return "cancelled";
      default: return "unknown error";
    }
  }
  void release() {
    if (scene_) rtcReleaseScene(scene_);
    if (device_) rtcReleaseDevice(device_);
    scene_ = nullptr;
    device_ = nullptr;
  }

  /// Embree asserts (and is undefined without assertions) on rays outside
  /// its domain: coordinates beyond ±1.844e18 or not finite, tnear < 0. Those,
  /// and the rays our traversal refuses (zero direction, tnear > tfar or NaN),
  /// are misses, as in every variant of ours.
  static bool accepts(const Ray& r) {
    constexpr float kLarge = 1.844e18f;  // Embree's FLT_LARGE
    auto ok = [](Vec3f v) { return std::abs(v.x) <= kLarge && std::abs(v.y) <= kLarge && std::abs(v.z) <= kLarge; };
    return ok(r.org) && ok(r.dir) && (r.dir.x != 0 || r.dir.y != 0 || r.dir.z != 0) && r.tnear >= 0.0f &&
           r.tnear <= r.tfar;
  }

  Hit intersect(RTCIntersectContext& ctx, const Ray& ray) const {
    if (!accepts(ray)) return Hit{};
    RTCRayHit rh;
    rh.ray.org_x = ray.org.x; rh.ray.org_y = ray.org.y; rh.ray.org_z = ray.org.z;
    rh.ray.dir_x = ray.dir.x; rh.ray.dir_y = ray.dir.y; rh.ray.dir_z = ray.dir.z;
    rh.ray.tnear = ray.tnear;
    rh.ray.tfar = ray.tfar;
    rh.ray.time = 0.0f;
    rh.ray.mask = ~0u;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene_, &ctx, &rh);
    Hit h;
    if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) h = {rh.ray.tfar, rh.hit.primID, rh.hit.u};
    return h;
  }

  void intersect8(RTCIntersectContext& ctx, std::span<const Ray> rays, std::span<Hit> hits, size_t first,
                  size_t n) const {
    alignas(32) int valid[8];
    alignas(32) RTCRayHit8 rh;
    for (size_t k = 0; k < 8; ++k) {
      // Inactive lanes (past n, or rays Embree does not accept) carry a benign ray.
      static const Ray kBenign{{0, 0, 0}, {0, 0, 1}, 0.0f, 0.0f};
      const Ray& given = rays[first + std::min(k, n - 1)];
      valid[k] = k < n && accepts(given) ? -1 : 0;
      const Ray& ray = valid[k] ? given : kBenign;
      rh.ray.org_x[k] = ray.org.x; rh.ray.org_y[k] = ray.org.y; rh.ray.org_z[k] = ray.org.z;
      rh.ray.dir_x[k] = ray.dir.x; rh.ray.dir_y[k] = ray.dir.y; rh.ray.dir_z[k] = ray.dir.z;
      rh.ray.tnear[k] = ray.tnear;
      rh.ray.tfar[k] = ray.tfar;
      rh.ray.time[k] = 0.0f;
      rh.ray.mask[k] = ~0u;
      rh.ray.id[k] = unsigned(k);
      rh.ray.flags[k] = 0;
      rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.primID[k] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect8(valid, scene_, &ctx, &rh);
    for (size_t k = 0; k < n; ++k) {
      Hit h;
      if (rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID) h = {rh.ray.tfar[k], rh.hit.primID[k], rh.hit.u[k]};
      hits[first + k] = h;
    }
  }
};

}  // namespace

nlohmann::json embree_library_info() {
  std::string log;
  RTCDevice device = nullptr;
  log = capture_stdout([&] { device = rtcNewDevice("verbose=1"); });
  if (device) rtcReleaseDevice(device);
  // "    Targets : SSE SSE2 ... AVX2 AVX512  (supported)": the best is the last.
  std::string isa;
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);) {
    size_t at = line.find("(supported)");
    if (line.find("Targets") == std::string::npos || at == std::string::npos) continue;
    std::istringstream words(line.substr(0, at));
    for (std::string w; words >> w;) isa = w;
  }
  return {{"version", RTC_VERSION_STRING}, {"isa", isa}};
}

VariantInfo embree_variant() {
  return {"embree", "Embree", "Intel Embree 3's curve BVH (flat Bézier ribbons, tessellation rate 2^L): the baseline",
          false, [] { return std::make_unique<EmbreeVariant>(false); }, /*exact=*/false, embree_options()};
}

VariantInfo embree_compact_variant() {
  return {"embree-compact", "Embree compact",
          "Embree 3 with RTC_SCENE_FLAG_COMPACT: its memory-saving layout", false,
          [] { return std::make_unique<EmbreeVariant>(true); }, /*exact=*/false, embree_options()};
}

}  // namespace hb

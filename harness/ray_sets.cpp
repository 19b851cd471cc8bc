#include "harness/ray_sets.h"

#include <memory>

#include "core/error.h"
#include "variants/registry.h"

namespace hb {

RayKind parse_ray_kind(const std::string& s) {
  if (s == "coherent") return RayKind::coherent;
  if (s == "incoherent") return RayKind::incoherent;
  throw Error("unknown ray kind '" + s + "'; known: coherent, incoherent");
}
const char* ray_kind_name(RayKind k) { return k == RayKind::coherent ? "coherent" : "incoherent"; }

Box3f curves_bounds(const std::vector<Curve>& curves) {
  Box3f b;
  for (const Curve& c : curves) b.extend(bounds(c));
  return b;
}

std::vector<Ray> make_rays(const std::vector<Curve>& curves, RayKind kind, const RaySetConfig& cfg) {
  if (cfg.width == 0 || cfg.height == 0) throw Error("ray image size must be at least 1 × 1");
  Camera cam = cfg.camera ? *cfg.camera : frame_bounds(curves_bounds(curves));
  std::vector<Ray> primary = coherent_rays(cam, cfg.width, cfg.height);
  if (kind == RayKind::coherent) return primary;
  auto shared = std::make_shared<const std::vector<Curve>>(curves);
  std::unique_ptr<Variant> v = find_variant("woop-b").make();
  VariantParams p;
  p.levels = cfg.levels;
  v->build(shared, p);
  std::vector<Hit> hits(primary.size());
  v->trace(primary, hits);
  float tnear = cfg.tnear;
  if (!(tnear > 0)) {
    float rmax = 0;
    for (const Curve& c : curves) rmax = std::max(rmax, max_radius(c));
    tnear = 2.0f * rmax;
  }
  return incoherent_rays(primary, hits, cfg.seed, tnear);
}

}  // namespace hb

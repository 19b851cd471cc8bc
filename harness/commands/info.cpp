// hairbench info: what a model holds, as JSON: sizes, bounds, radii, the
// curvature d_max and how many segments Algorithm 1 makes per θ, or the θ that
// gives a number of segments per curve.
#include <algorithm>
#include <cmath>

#include "core/curve/segment.h"
#include "core/curve/theta_search.h"
#include "harness/cli.h"

namespace hb::cli {

void add_info(CLI::App& app) {
  struct Args {
    ModelArgs model;
    std::vector<float> thetas;
    std::vector<double> per_curve;
    std::string out = "-";
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("info", "print a model's statistics as JSON");
  args->model.add_to(*sub);
  CLI::Option* theta = sub->add_option("--theta", args->thetas, "θ to report segments per curve for (repeatable)")
                           ->check(CLI::PositiveNumber);
  sub->add_option("--segments-per-curve", args->per_curve,
                  "instead of --theta: find the θ whose segment count is closest to X × curves, and report it "
                  "(repeatable)")
      ->excludes(theta);
  sub->add_option("--out", args->out, "output file (- = stdout)")->capture_default_str();
  sub->callback([args] {
    HairModel m = args->model.load();
    std::vector<Curve> curves = catmull_rom_curves(m);
    Box3f b = m.bounds();
    float rmin = INFINITY, rmax = -INFINITY;
    for (const Vec4f& p : m.points) rmin = std::min(rmin, p.w), rmax = std::max(rmax, p.w);
    std::vector<float> dmax(curves.size());
    for (size_t i = 0; i < curves.size(); ++i) dmax[i] = curvature_dmax(curves[i]);
    std::sort(dmax.begin(), dmax.end());
    auto pct = [&](double q) { return dmax.empty() ? 0.0f : dmax[size_t(q * double(dmax.size() - 1))]; };
    size_t degenerate = 0;
    for (const Curve& c : curves) degenerate += (c.cp[0].xyz() == c.cp[3].xyz()) ? 1 : 0;
    nlohmann::json j;
    j["path"] = args->model.path;
    j["strands"] = m.strand_count();
    j["points"] = m.points.size();
    j["curves"] = curves.size();
    j["zero_length_curves"] = degenerate;
    j["bbox"] = {{b.lower.x, b.lower.y, b.lower.z}, {b.upper.x, b.upper.y, b.upper.z}};
    j["radius"] = {{"min", rmin}, {"max", rmax}};
    j["dmax_percentiles"] = {{"p10", pct(0.1)}, {"p50", pct(0.5)}, {"p90", pct(0.9)}, {"p99", pct(0.99)},
                             {"max", pct(1.0)}};
    nlohmann::json seg = nlohmann::json::array();
    for (float t : args->thetas) {
      size_t n = subdivide_curves(curves, t).size();
      seg.push_back({{"theta", t}, {"segments", n}, {"per_curve", double(n) / double(curves.size())}});
    }
    if (!args->per_curve.empty()) {
      SegmentCounter counter(curves);
      for (double x : args->per_curve) {
        ThetaForCount found = theta_for_segments_per_curve(counter, x);
        seg.push_back({{"segments_per_curve", x}, {"theta", found.theta}, {"segments", found.segments},
                       {"per_curve", double(found.segments) / double(curves.size())}});
      }
    }
    j["segments"] = seg;
    write_json(args->out, j);
  });
}

}  // namespace hb::cli

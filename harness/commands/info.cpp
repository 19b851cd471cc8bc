// hairbench info: what a model holds, as JSON: sizes, bounds, radii, the
// curvature d_max and how many segments Algorithm 1 makes per θ, or the θ that
// gives a number of segments per curve.
#include <algorithm>
#include <cmath>

#include "core/curve/segment.h"
#include "core/curve/theta_search.h"
#include "harness/cli.h"

namespace hb::cli {
namespace {

/// p10, p50, p90, p99 and max of sorted values, divided by `unit`.
nlohmann::json percentiles(const std::vector<float>& sorted, float unit) {
  auto pct = [&](double q) { return sorted.empty() ? 0.0f : sorted[size_t(q * double(sorted.size() - 1))] / unit; };
  return {{"p10", pct(0.1)}, {"p50", pct(0.5)}, {"p90", pct(0.9)}, {"p99", pct(0.99)}, {"max", pct(1.0)}};
}

/// Curves per strand, and the d_max percentiles again in units of the median
/// radius and of the bounding-box diagonal, so models of different scales
/// (their units differ by orders of magnitude) compare. `dmax` is sorted.
void add_model_shape(nlohmann::json& j, const HairModel& m, const std::vector<float>& dmax) {
  size_t lo = SIZE_MAX, hi = 0;
  for (size_t k = 0; k < m.strand_count(); ++k) {
    const size_t c = m.strand_size(k) >= 2 ? m.strand_size(k) - 1 : 0;
    lo = std::min(lo, c), hi = std::max(hi, c);
  }
  const size_t strands = m.strand_count();
  j["curves_per_strand"] = {{"mean", strands ? double(m.curve_count()) / double(strands) : 0.0},
                            {"min", strands ? lo : 0},
                            {"max", hi}};
  std::vector<float> radii(m.points.size());
  for (size_t i = 0; i < radii.size(); ++i) radii[i] = m.points[i].w;
  std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
  const float median_radius = radii.empty() ? 0.0f : radii[radii.size() / 2];
  const Box3f b = m.bounds();
  const float diagonal = length(b.upper - b.lower);
  j["radius"]["median"] = median_radius;
  j["bbox_diagonal"] = diagonal;
  j["dmax_percentiles_in_radius"] = percentiles(dmax, median_radius);
  j["dmax_percentiles_in_diagonal"] = percentiles(dmax, diagonal);
}

}  // namespace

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
    LoadReport report;
    HairModel m = args->model.load(&report);
    std::vector<Curve> curves = catmull_rom_curves(m);
    Box3f b = m.bounds();
    float rmin = INFINITY, rmax = -INFINITY;
    for (const Vec4f& p : m.points) rmin = std::min(rmin, p.w), rmax = std::max(rmax, p.w);
    std::vector<float> dmax(curves.size());
    for (size_t i = 0; i < curves.size(); ++i) dmax[i] = curvature_dmax(curves[i]);
    std::sort(dmax.begin(), dmax.end());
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
    j["dmax_percentiles"] = percentiles(dmax, 1.0f);
    add_model_shape(j, m, dmax);
    j["format"] = model_format_name(report.format);
    j["strands_skipped"] = report.strands_skipped;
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

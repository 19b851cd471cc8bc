#include "harness/cli.h"

#include <fstream>
#include <iostream>

#include "core/curve/theta_search.h"
#include "core/error.h"
#include "core/hair/load.h"
#include "harness/sweep/results_writer.h"

namespace hb::cli {

void ModelArgs::add_to(CLI::App& app) {
  app.add_option("MODEL", path,
                 "hair model, told by its content: .hair (Cem Yuksel), .tfx (AMD TressFX 4 or 3 binary, or "
                 "TressFX 2 text), .data (USC-HairSalon)")
      ->required();
  app.add_option("--radius", radius,
                 "strand radius in model units (required for .tfx and .data, which carry no widths; overrides "
                 ".hair thickness)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--densify", densify, "add K follower strands around every strand (0 = none)");
  app.add_option("--model-seed", seed, "seed of --densify")->capture_default_str();
}

HairModel ModelArgs::load(LoadReport* report) const {
  return load_model(path, LoadOptions{radius, densify, seed}, report);
}

void CameraArgs::add_to(CLI::App& app) {
  app.add_option("--up-axis", up_axis,
                 "the model's up axis: y (TressFX, the generated models) or z (Cem Yuksel's .hair)")
      ->check(CLI::IsMember({"y", "z"}))
      ->capture_default_str();
  app.add_option("--front", front,
                 "the side the model faces, where the default camera stands: +x -x +y -y +z -z (default: +z for "
                 "y up, as the generated models face; +y for z up, as Cem Yuksel's do; TressFX assets face -z)")
      ->check(CLI::IsMember({"+x", "-x", "+y", "-y", "+z", "-z"}));
  app.add_option("--eye", eye, "camera position x y z (default: framing the model from the front)")->expected(3);
  app.add_option("--look-at", look_at, "camera target x y z (default: the model's centre)")->expected(3);
  app.add_option("--up", up, "camera up vector x y z (default: the up axis)")->expected(3);
  app.add_option("--fov", fov, "vertical field of view, degrees")->capture_default_str();
}

CameraSpec CameraArgs::spec() const {
  CameraSpec s;
  s.up_axis = parse_up_axis(up_axis);
  if (!front.empty()) s.front = parse_side(front);
  auto vec = [](const std::vector<float>& v) { return v.empty() ? std::optional<Vec3f>() : Vec3f{v[0], v[1], v[2]}; };
  s.eye = vec(eye);
  s.look_at = vec(look_at);
  s.up = vec(up);
  s.fov_deg = fov;
  return s;
}

void ThetaArgs::add_to(CLI::App& app, const std::string& theta_help, bool theta_default) {
  CLI::Option* t = app.add_option("--theta", theta, theta_help)->check(CLI::PositiveNumber);
  if (theta_default) t->capture_default_str();
  app.add_option("--segments-per-curve", segments_per_curve,
                 "instead of --theta: the θ whose Algorithm 1 segment count is closest to X × curves of this "
                 "model (X ≥ 1; a tie goes to fewer segments)")
      ->excludes(t);
}

float ThetaArgs::resolve(const std::vector<Curve>& curves) const {
  if (!segments_per_curve) return theta;
  ThetaForCount found = theta_for_segments_per_curve(SegmentCounter(curves), *segments_per_curve);
  std::cerr << "segments per curve " << *segments_per_curve << ": θ=" << theta_text(found.theta) << " gives "
            << found.segments << " segments over " << curves.size() << " curves ("
            << double(found.segments) / double(curves.size()) << " per curve)\n";
  return found.theta;
}

void add_threads(CLI::App& app, unsigned& threads) {
  app.add_option("--threads", threads, "worker threads (0 = all cores)")->capture_default_str();
}

void write_json(const std::string& path, const nlohmann::json& j) {
  if (path == "-") {
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::ofstream out(path);
  if (!out) throw Error(path + ": cannot open for writing");
  out << j.dump(2) << "\n";
  if (!out) throw Error(path + ": write error");
}

}  // namespace hb::cli

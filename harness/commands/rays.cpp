// hairbench rays: a model's coherent (camera) or incoherent (secondary) rays.
#include <iostream>

#include "harness/cli.h"
#include "harness/ray_sets.h"

namespace hb::cli {

namespace {
Vec3f parse_vec3(const std::vector<float>& v) { return {v[0], v[1], v[2]}; }
}  // namespace

void add_rays(CLI::App& app) {
  struct Args {
    ModelArgs model;
    std::string kind, out;
    RaySetConfig cfg;
    std::vector<float> eye, look_at;
    float fov = 40.0f;
    unsigned threads = 0;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "rays", "write a ray set: coherent = pinhole primary rays in 8×8 tiles; incoherent = one uniformly random "
              "secondary ray from each primary hit");
  args->model.add_to(*sub);
  sub->add_option("--kind", args->kind, "coherent or incoherent")
      ->required()
      ->check(CLI::IsMember({"coherent", "incoherent"}));
  sub->add_option("--width", args->cfg.width, "image width in pixels")->capture_default_str();
  sub->add_option("--height", args->cfg.height, "image height in pixels")->capture_default_str();
  sub->add_option("--seed", args->cfg.seed, "seed of incoherent directions")->capture_default_str();
  sub->add_option("--tnear", args->cfg.tnear, "tnear of incoherent rays (default: 2 × largest radius)");
  sub->add_option("--eye", args->eye, "camera position x y z (default: framing the model from +z)")->expected(3);
  sub->add_option("--look-at", args->look_at, "camera target x y z (default: the model's centre)")->expected(3);
  sub->add_option("--fov", args->fov, "vertical field of view, degrees")->capture_default_str();
  sub->add_option("--levels", args->cfg.levels, "L: 2^L line pieces per curve")->capture_default_str();
  sub->add_option("--out", args->out, "output ray file (float32 × 8 per ray)")->required();
  add_threads(*sub, args->threads);
  sub->callback([args] {
    std::vector<Curve> curves = catmull_rom_curves(args->model.load());
    Camera cam = frame_bounds(curves_bounds(curves), args->fov);
    if (!args->look_at.empty()) cam.look_at = parse_vec3(args->look_at);
    if (!args->eye.empty()) cam.eye = parse_vec3(args->eye);
    args->cfg.camera = cam;
    std::vector<Ray> rays;
    with_threads(args->threads, [&] { rays = make_rays(curves, parse_ray_kind(args->kind), args->cfg); });
    write_rays(args->out, rays);
    std::cerr << "wrote " << args->out << ": " << rays.size() << " " << args->kind << " rays\n";
  });
}

}  // namespace hb::cli

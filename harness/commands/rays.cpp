// hairbench rays: a model's coherent (camera) or incoherent (secondary) rays.
#include <iostream>

#include "harness/cli.h"
#include "harness/ray_sets.h"

namespace hb::cli {

void add_rays(CLI::App& app) {
  struct Args {
    ModelArgs model;
    std::string kind, out;
    RaySetConfig cfg;
    CameraArgs camera;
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
  args->camera.add_to(*sub);
  sub->add_option("--levels", args->cfg.levels, "L: 2^L line pieces per curve")->capture_default_str();
  sub->add_option("--out", args->out, "output ray file (float32 × 8 per ray)")->required();
  add_threads(*sub, args->threads);
  sub->callback([args] {
    std::vector<Curve> curves = catmull_rom_curves(args->model.load());
    args->cfg.camera = camera_for(curves_bounds(curves), args->camera.spec());
    std::vector<Ray> rays;
    with_threads(args->threads, [&] { rays = make_rays(curves, parse_ray_kind(args->kind), args->cfg); });
    write_rays(args->out, rays);
    std::cerr << "wrote " << args->out << ": " << rays.size() << " " << args->kind << " rays\n";
  });
}

}  // namespace hb::cli

// hairbench render: a shaded picture of a model, or a heatmap of a variant's
// traversal cost per pixel, from the coherent rays' camera.
#include <iostream>

#include "core/error.h"
#include "harness/cli.h"
#include "harness/render.h"
#include "variants/registry.h"

namespace hb::cli {

void add_render(CLI::App& app) {
  struct Args {
    ModelArgs model;
    std::string variant = "woop-b", out;
    VariantParams params;
    ThetaArgs theta;
    CameraArgs camera;
    unsigned width = 1024, height = 1024, threads = 0;
    uint64_t max_cost = 0;
    bool heatmap = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "render", "picture of a model through a variant (.png or .exr): shaded hair, or --heatmap of traversal cost");
  args->model.add_to(*sub);
  sub->add_option("--variant", args->variant, "a name from `hairbench variants`")->capture_default_str();
  args->theta.add_to(*sub, "θ for variants over Bθ");
  sub->add_option("--levels", args->params.levels, "L: 2^L line pieces per curve")->capture_default_str();
  sub->add_option("--width", args->width, "image width (the coherent rays' camera)")->capture_default_str();
  sub->add_option("--height", args->height, "image height")->capture_default_str();
  args->camera.add_to(*sub);
  sub->add_option("--out", args->out, "image file: .png (sRGB, 8 bit) or .exr (linear, half)")->required();
  sub->add_flag("--heatmap", args->heatmap, "colour each pixel by the nodes + leaves its ray visits, with a legend");
  sub->add_option("--max-cost", args->max_cost, "heatmap: the cost drawn brightest (0 = the image's largest), "
                                                "to compare variants at one scale")->capture_default_str();
  add_threads(*sub, args->threads);
  sub->callback([args] {
    const VariantInfo& info = find_variant(args->variant);
    if (info.uses_theta && !args->theta.given())
      throw Error("variant " + info.name + " is built over Bθ: give --theta or --segments-per-curve");
    auto curves = std::make_shared<const std::vector<Curve>>(catmull_rom_curves(args->model.load()));
    if (info.uses_theta) args->params.theta = args->theta.resolve(*curves);
    RaySetConfig rc;
    rc.width = args->width;
    rc.height = args->height;
    rc.levels = args->params.levels;
    rc.camera = camera_for(curves_bounds(*curves), args->camera.spec());
    with_threads(args->threads, [&] {
      std::unique_ptr<Variant> v = info.make();
      v->build(curves, args->params);
      if (args->heatmap) {
        uint64_t top = render_heatmap(*v, *curves, rc, args->max_cost, args->out);
        std::cerr << args->out << ": heatmap of " << info.name << ", largest cost " << top << " nodes + leaves\n";
      } else {
        render_shaded(*v, *curves, rc, args->out);
        std::cerr << args->out << ": " << curves->size() << " curves through " << info.name << "\n";
      }
    });
  });
}

}  // namespace hb::cli

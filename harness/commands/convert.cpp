// hairbench convert: any model the suite reads (after --radius and --densify)
// written as .hair, to read it back without options, or as pbrt-v4 curves, to
// render the traced geometry in another renderer.
#include <iostream>

#include "core/error.h"
#include "core/hair/file_io.h"
#include "core/hair/hair_file.h"
#include "core/hair/pbrt_file.h"
#include "harness/cli.h"

namespace hb::cli {

void add_convert(CLI::App& app) {
  struct Args {
    ModelArgs model;
    std::string out;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "convert",
      "write a model as .hair (Cem Yuksel's format, per-point thickness = 2 × radius: reads back to the same "
      "points and radii) or .pbrt (pbrt-v4 Shape \"curve\" statements, type cylinder, basis bezier: the cubic "
      "Béziers the suite traces, widths = 2 × radius; one statement per strand of one radius, else per curve)");
  args->model.add_to(*sub);
  sub->add_option("--out", args->out, "output file: .hair or .pbrt (by extension)")->required();
  sub->callback([args] {
    const std::string ext = lower_extension(args->out);
    if (ext != ".hair" && ext != ".pbrt")
      throw Error(args->out + ": unknown output extension \"" + ext + "\" (known: .hair, .pbrt)");
    LoadReport report;
    const HairModel m = args->model.load(&report);
    if (ext == ".hair") {
      write_hair(args->out, m, kHairSegments | kHairPoints | kHairThickness, "hairbench convert");
    } else {
      write_pbrt_curves(args->out, m,
                        "hairbench convert " + args->model.path + ": " + std::to_string(m.strand_count()) +
                            " strands, " + std::to_string(m.curve_count()) + " cubic Bézier curves");
    }
    std::cerr << "wrote " << args->out << ": " << m.strand_count() << " strands, " << m.curve_count()
              << " curves (" << model_format_name(report.format) << " in";
    if (report.strands_skipped) std::cerr << ", " << report.strands_skipped << " strands skipped";
    std::cerr << ")\n";
  });
}

}  // namespace hb::cli

// hairbench export-curves: the model's Bézier curves as raw float32, for
// other tools (and to check our Catmull-Rom conversion from outside).
#include <fstream>

#include "core/error.h"
#include "harness/cli.h"

namespace hb::cli {

void add_export_curves(CLI::App& app) {
  struct Args {
    ModelArgs model;
    std::string out;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "export-curves", "write the model's cubic Béziers: float32 × 16 per curve (4 × x y z radius), curve order");
  args->model.add_to(*sub);
  sub->add_option("--out", args->out, "output .bin file")->required();
  sub->callback([args] {
    std::vector<Curve> curves = catmull_rom_curves(args->model.load());
    std::ofstream out(args->out, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(args->out + ": cannot open for writing");
    out.write(reinterpret_cast<const char*>(curves.data()), std::streamsize(curves.size() * sizeof(Curve)));
    if (!out) throw Error(args->out + ": write error");
  });
}

}  // namespace hb::cli

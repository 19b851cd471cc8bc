#include "harness/cli.h"

#include <fstream>
#include <iostream>

#include "core/error.h"
#include "core/hair/load.h"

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

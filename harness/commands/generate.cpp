// hairbench generate: a procedural model (wavy, curly, fur) as a .hair file.
#include <iostream>

#include "core/hair/generate.h"
#include "core/hair/hair_file.h"
#include "harness/cli.h"

namespace hb::cli {

void add_generate(CLI::App& app) {
  struct Args {
    std::string style, out;
    unsigned strands = 0;
    uint64_t seed = 1;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("generate", "write a procedural hair model (deterministic by seed) as .hair");
  sub->add_option("--style", args->style, "wavy (human, gentle waves), curly (human, tight curls) or fur (dog)")
      ->required()
      ->check(CLI::IsMember({"wavy", "curly", "fur"}));
  sub->add_option("--strands", args->strands, "strand count (default: the paper's scale, 34k / 45k / 250k)");
  sub->add_option("--seed", args->seed, "random seed")->capture_default_str();
  sub->add_option("--out", args->out, "output .hair file")->required();
  sub->callback([args] {
    HairStyle style = parse_style(args->style);
    HairModel m = generate_hair(style, args->strands, args->seed);
    write_hair(args->out, m);
    std::cerr << "wrote " << args->out << ": " << m.strand_count() << " strands, " << m.curve_count()
              << " curves\n";
  });
}

}  // namespace hb::cli

// hairbench merge: join the folders of a sharded sweep into one.
#include <fstream>
#include <iostream>

#include "harness/cli.h"
#include "harness/sweep/merge.h"

namespace hb::cli {

void add_merge(CLI::App& app) {
  struct Args {
    std::vector<std::string> dirs;
    std::string out;
    MergeOptions options;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("merge", "join the results folders of a sharded sweep (same config) into one");
  sub->add_option("DIR", args->dirs, "results folders written by `hairbench sweep --shard K/N`")->required();
  sub->add_option("--out", args->out, "the merged folder (must not exist)")->required();
  sub->add_flag("--mixed-hosts", args->options.mixed_hosts, "merge rows measured on different hosts anyway");
  sub->callback([args] {
    std::string note = merge_sweeps(args->dirs, args->out, args->options);
    std::cerr << note << "\n";
    std::ifstream summary(args->out + "/summary.md");
    std::cout << summary.rdbuf();
  });
}

}  // namespace hb::cli

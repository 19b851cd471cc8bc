// hairbench sweep: run a JSON config (configs/README.md) into a results folder.
#include <cstdlib>
#include <iostream>

#include "core/error.h"
#include "harness/cli.h"
#include "harness/sweep/config.h"
#include "harness/sweep/runner.h"

namespace hb::cli {

namespace {
/// "K/N" → (K, N).
std::pair<unsigned, unsigned> parse_shard(const std::string& s, const std::string& what) {
  size_t slash = s.find('/');
  char* end = nullptr;
  unsigned long k = 0, n = 0;
  if (slash != std::string::npos) {
    k = std::strtoul(s.c_str(), &end, 10);
    if (end == s.c_str() + slash) n = std::strtoul(s.c_str() + slash + 1, &end, 10);
  }
  if (slash == std::string::npos || *end != '\0' || n == 0 || k >= n)
    throw Error(what + " '" + s + "': expected K/N with 0 ≤ K < N, e.g. 0/4");
  return {unsigned(k), unsigned(n)};
}

/// The shard Slurm's job array gives this task, if any.
std::optional<std::pair<unsigned, unsigned>> slurm_shard() {
  const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
  const char* count = std::getenv("SLURM_ARRAY_TASK_COUNT");
  if (!id || !count) return std::nullopt;
  const char* min = std::getenv("SLURM_ARRAY_TASK_MIN");
  long k = std::atol(id) - (min ? std::atol(min) : 0);
  return parse_shard(std::to_string(k) + "/" + count, "SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN / SLURM_ARRAY_TASK_COUNT");
}
}  // namespace

void add_sweep(CLI::App& app) {
  struct Args {
    std::string config, out, shard;
    bool resume = false, keys = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "sweep",
      "run a sweep config: models × θ × variants × ray kinds × threads, into results.csv and meta.json.\n"
      "Every key of a config is in configs/README.md (or `hairbench sweep --keys`).");
  sub->add_option("CONFIG", args->config, "the sweep's JSON config, e.g. configs/quick.json");
  sub->add_option("--out", args->out, "results folder (default: results/<name>/, or results/<name>/shard-K-of-N/)");
  sub->add_flag("--resume", args->resume, "complete an interrupted sweep in --out: run only the builds it lacks");
  sub->add_option("--shard", args->shard,
                  "run only slice K of N (0 ≤ K < N) of the builds; default from SLURM_ARRAY_TASK_ID/COUNT when set");
  sub->add_flag("--keys", args->keys, "print every config key with its type, default and meaning (Markdown), and exit");
  sub->callback([args] {
    if (args->keys) {
      std::cout << config_keys_markdown();
      return;
    }
    if (args->config.empty()) throw Error("sweep: give a CONFIG file (see configs/README.md)");
    SweepConfig c = read_sweep_config(args->config);
    SweepOptions o;
    o.resume = args->resume;
    if (!args->shard.empty()) std::tie(o.shard, o.shards) = parse_shard(args->shard, "--shard");
    else if (auto s = slurm_shard()) std::tie(o.shard, o.shards) = *s;
    o.out_dir = args->out;
    if (o.out_dir.empty()) {
      o.out_dir = "results/" + c.name;
      if (o.shards > 1) o.out_dir += "/shard-" + std::to_string(o.shard) + "-of-" + std::to_string(o.shards);
    }
    run_sweep(c, o);
  });
}

}  // namespace hb::cli

// The sweep end to end on tiny models: every row and column, provenance, the
// refusal of an existing folder, a sweep killed mid-run and resumed to the
// rows an uninterrupted run gives, shards merged back to the whole.
#include <gtest/gtest.h>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include "core/bvh/leaf_boxes16.h"
#include "core/curve/theta_search.h"
#include "core/error.h"
#include "core/hair/generate.h"
#include "core/hair/hair_model.h"
#include "harness/sweep/config.h"
#include "harness/sweep/merge.h"
#include "harness/sweep/runner.h"
#include "tests/test_files.h"

extern char** environ;

namespace hb {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json tiny_config(bool with_embree) {
  json j = json::parse(R"({
    "name": "tiny",
    "models": [{"name": "curly-t", "generate": {"style": "curly", "strands": 40, "seed": 2}, "thetas": [0.05, 0.015]},
               {"name": "fur-t", "generate": {"style": "fur", "strands": 300, "seed": 2}, "thetas": [0.1]}],
    "variants": ["aabb-b", "woop-b", "woop-bt", "quant-bt"],
    "rays": {"coherent": {"width": 32, "height": 24}, "incoherent": {}},
    "threads": [1, 2], "warmup": 0, "repetitions": 2
  })");
  if (with_embree) j["variants"].push_back("embree");
  return j;
}

SweepConfig tiny(bool with_embree, const std::string& dir) {
  return parse_sweep_config(tiny_config(with_embree), dir + "/tiny.json");
}

/// Columns that do not depend on timing or the process's memory: equal between any two runs of one config.
const std::set<std::string> kTimed = {"seconds", "traces", "mrps", "paired_mrps", "build_s", "prim_gen_s",
                                      "compress_s", "build_peak_mem"};

/// The rows' untimed cells, keyed by build, ray kind, threads and repetition.
std::map<std::string, std::vector<std::string>> untimed(const std::vector<ResultRow>& rows) {
  std::map<std::string, std::vector<std::string>> out;
  for (const ResultRow& r : rows) {
    std::vector<std::string> cells;
    for (size_t i = 0; i < result_columns().size(); ++i)
      if (!kTimed.count(result_columns()[i])) cells.push_back(r.cells()[i]);
    std::string key = build_key(r) + "|" + r.get("ray_kind") + "|" + r.get("threads") + "|" + r.get("rep");
    EXPECT_TRUE(out.emplace(key, cells).second) << "row " << key << " twice";
  }
  return out;
}

std::vector<ResultRow> rows_of(const fs::path& dir) { return read_results((dir / "results.csv").string()); }

TEST(Sweep, PairedWithTimesThatVariantBesideEveryOther) {
  test::TempDir dir;
  json j = tiny_config(true);
  j["models"].erase(1);
  j["paired_with"] = "embree";
  j["min_pass_seconds"] = 0.002;
  SweepConfig c = parse_sweep_config(j, dir.str() + "/tiny.json");
  run_sweep(c, {.out_dir = dir.str()});
  std::vector<ResultRow> rows = rows_of(dir.path);
  ASSERT_EQ(rows.size(), plan_sweep(c).size() * 2 * 2 * 2);
  for (const ResultRow& r : rows) {
    SCOPED_TRACE(build_key(r) + " " + r.get("ray_kind") + " " + r.get("threads") + " " + r.get("rep"));
    // Each pass traced its rays until it had lasted min_pass_seconds (to within half a trace);
    // `seconds` is one trace's.
    EXPECT_GE(std::stod(r.get("seconds")) * (std::stod(r.get("traces")) + 0.5), 0.002 * (1 - 1e-6));
    if (r.get("variant") == "embree") {
      EXPECT_EQ(r.get("paired_variant"), "");  // not beside itself
      EXPECT_EQ(r.get("paired_mrps"), "");
    } else {
      EXPECT_EQ(r.get("paired_variant"), "embree");
      EXPECT_GT(std::stod(r.get("paired_mrps")), 0);
    }
  }
}

TEST(Sweep, WritesEveryRowWithProvenance) {
  test::TempDir dir;
  SweepConfig c = tiny(true, dir.str());
  run_sweep(c, {.out_dir = dir.str()});
  std::vector<ResultRow> rows = rows_of(dir.path);
  size_t builds = plan_sweep(c).size();
  ASSERT_EQ(builds, 2 * 3 + 2 * 2 + 2u);  // per model: aabb-b, woop-b, embree + θ × (woop-bt, quant-bt)
  ASSERT_EQ(rows.size(), builds * 2 /*kinds*/ * 2 /*threads*/ * 2 /*reps*/);
  std::map<std::string, std::string> hits_by;  // (build, kind, rep) → hits: equal over thread counts
  for (const ResultRow& r : rows) {
    SCOPED_TRACE(build_key(r) + " " + r.get("ray_kind") + " " + r.get("threads"));
    bool embree = r.get("variant") == "embree";
    bool over_b = r.get("variant") == "aabb-b" || r.get("variant") == "woop-b" || embree;
    EXPECT_EQ(r.get("theta").empty(), over_b);
    EXPECT_GT(std::stod(r.get("mrps")), 0);
    EXPECT_EQ(r.get("traces"), "1");  // min_pass_seconds 0: one trace a pass
    EXPECT_GT(std::stoull(r.get("rays")), 0u);
    uint64_t sum = 0;
    for (const char* m : {"mem_aabb", "mem_quant", "mem_obb", "mem_leaf", "mem_curves", "mem_bvh"}) sum += std::stoull(r.get(m));
    EXPECT_EQ(sum, std::stoull(r.get("mem_total")));
    EXPECT_EQ(r.get("visits_aabb").empty(), embree);  // Embree has no counters: empty, never 0
    EXPECT_EQ(r.get("bvh_hash").empty(), embree);
    EXPECT_EQ(r.get("host").empty(), false);
    if (!embree) {
      EXPECT_EQ(r.get("agree_rate"), "1");  // our variants give brute force's hits: all agree exactly
      EXPECT_EQ(r.get("agree_exact"), "1");
    }
    if (r.get("base_variant") == "quant-bt") { EXPECT_GT(std::stoull(r.get("nodes_quant")), 0u); }
    std::string key = build_key(r) + r.get("ray_kind") + r.get("rep");
    std::string det = r.get("hits") + r.get("visits_leaf") + r.get("piece_tests");
    auto [it, fresh] = hits_by.emplace(key, det);
    if (!fresh) { EXPECT_EQ(it->second, det) << "hits and counters differ between thread counts"; }
  }
  std::ifstream in(dir.path / "meta.json");
  json meta = json::parse(in);
  EXPECT_EQ(meta["config"], c.as_run);
  EXPECT_TRUE(meta["start"].is_string() && meta["end"].is_string());
  EXPECT_FALSE(meta["cpu"]["model"].get<std::string>().empty());
  EXPECT_GE(meta["cpu"]["cores"].get<int>(), 1);
  // "model" is its own key of /proc/cpuinfo, a number, not the prefix of "model name".
  std::string number = meta["cpu"]["model_number"].get<std::string>();
  if (!meta["cpu"]["family"].get<std::string>().empty()) {
    EXPECT_FALSE(number.empty());
    EXPECT_EQ(number.find_first_not_of("0123456789"), std::string::npos) << number;
  }
  EXPECT_FALSE(meta["embree"]["version"].get<std::string>().empty());
  EXPECT_TRUE(meta["compiler"].contains("flags"));
  EXPECT_TRUE(meta["huge_pages"]["asked"].is_boolean() && meta["huge_pages"]["transparent_hugepage"].is_string());
  EXPECT_EQ(meta["leaf_test_lanes"], have_leaf_tests16() ? 16 : 8);
  EXPECT_TRUE(meta["git"].contains("commit") && meta["git"].contains("dirty"));
  // No path of the checkout: clones of one commit write the same provenance
  // (config_file is the path as given, here the test's own absolute one).
  EXPECT_EQ(meta.dump().find(HB_SOURCE_DIR), std::string::npos) << "meta.json names the checkout's path";
  EXPECT_TRUE(fs::exists(dir.path / "summary.md"));

  // An existing folder is refused without --resume; with it, nothing is left to run.
  EXPECT_THROW(run_sweep(c, {.out_dir = dir.str()}), Error);
  run_sweep(c, {.out_dir = dir.str(), .resume = true});
  EXPECT_EQ(rows_of(dir.path).size(), rows.size());
  // A different config does not resume this folder.
  json other = tiny_config(true);
  other["repetitions"] = 3;
  EXPECT_THROW(run_sweep(parse_sweep_config(other, dir.str() + "/tiny.json"), {.out_dir = dir.str(), .resume = true}), Error);
}

TEST(Sweep, HeatmapsAndRendersWhenAsked) {
  test::TempDir dir;
  json j = tiny_config(true);
  j["models"].erase(1);
  j["variants"] = {"woop-b", "embree"};
  j["heatmaps"] = true;
  j["renders"] = true;
  run_sweep(parse_sweep_config(j, dir.str() + "/tiny.json"), {.out_dir = dir.str()});
  EXPECT_TRUE(fs::exists(dir.path / "heatmaps" / "curly-t-woop-b.png"));
  EXPECT_FALSE(fs::exists(dir.path / "heatmaps" / "curly-t-embree.png"));  // no counters, no heatmap
  EXPECT_TRUE(fs::exists(dir.path / "renders" / "curly-t.png"));
}

TEST(Sweep, AVariantsOwnLeafSizeBuildsAndLabelsItsRows) {
  test::TempDir dir;
  json j = tiny_config(false);
  j["models"].erase(1);
  j["variants"] = {"woop-b", {{"name", "woop-b"}, {"label", "woop-b-1"}, {"leaf_size", 1}}};
  j["threads"] = {1};
  run_sweep(parse_sweep_config(j, dir.str() + "/tiny.json"), {.out_dir = dir.str()});
  std::map<std::string, ResultRow> by;  // variant, ray kind → first repetition's row
  for (const ResultRow& r : rows_of(dir.path))
    if (r.get("rep") == "0") by.emplace(r.get("variant") + " " + r.get("ray_kind"), r);
  ASSERT_EQ(by.size(), 4u);
  for (const char* kind : {"coherent", "incoherent"}) {
    const ResultRow &four = by.at(std::string("woop-b ") + kind), &one = by.at(std::string("woop-b-1 ") + kind);
    EXPECT_EQ(four.get("leaf_size"), "4");
    EXPECT_EQ(one.get("leaf_size"), "1");
    EXPECT_EQ(one.get("base_variant"), "woop-b");
    EXPECT_EQ(one.get("leaves"), one.get("segments"));  // one segment per leaf
    EXPECT_LT(std::stoull(four.get("leaves")), std::stoull(one.get("leaves")));
    EXPECT_EQ(four.get("hits"), one.get("hits"));
    EXPECT_EQ(one.get("agree_exact"), "1");
  }
}

TEST(Sweep, KilledAndResumedEqualsUninterrupted) {
  test::TempDir whole, killed;
  SweepConfig c = tiny(false, whole.str());
  run_sweep(c, {.out_dir = whole.str()});

  // The same sweep through the command line, killed once its first build's rows are written.
  fs::create_directories(killed.path);
  std::string config = (killed.path / "tiny.json").string();
  std::ofstream(config) << tiny_config(false).dump();
  std::string out = (killed.path / "out").string();
  std::vector<std::string> argv_s = {HB_CLI, "sweep", config, "--out", out};
  std::vector<char*> argv;
  for (std::string& s : argv_s) argv.push_back(s.data());
  argv.push_back(nullptr);
  pid_t pid;
  ASSERT_EQ(posix_spawn(&pid, HB_CLI, nullptr, nullptr, argv.data(), environ), 0);
  size_t rows_at_kill = 0;
  for (int i = 0; i < 20000 && rows_at_kill == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    try {
      if (fs::exists(out + "/results.csv")) rows_at_kill = rows_of(out).size();
    } catch (const Error&) {
    }
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  size_t total = rows_of(whole.path).size();
  ASSERT_GT(rows_at_kill, 0u);
  std::vector<ResultRow> partial = rows_of(out);
  if (WIFSIGNALED(status)) { EXPECT_LT(partial.size(), total) << "killed, yet every row is there"; }
  // Whatever the moment, the file holds whole builds only.
  std::map<std::string, size_t> per_build;
  for (const ResultRow& r : partial) ++per_build[build_key(r)];
  for (const auto& [key, n] : per_build) EXPECT_EQ(n, 2u * 2 * 2) << key;

  run_sweep(parse_sweep_config(tiny_config(false), config), {.out_dir = out, .resume = true});
  EXPECT_EQ(untimed(rows_of(out)), untimed(rows_of(whole.path)));
}

TEST(Sweep, ShardsMergeToTheWhole) {
  test::TempDir whole, s0, s1, merged, mixed;
  SweepConfig c = tiny(false, whole.str());
  run_sweep(c, {.out_dir = whole.str()});
  run_sweep(c, {.out_dir = s0.str(), .shard = 0, .shards = 2});
  run_sweep(c, {.out_dir = s1.str(), .shard = 1, .shards = 2});
  EXPECT_LT(rows_of(s0.path).size(), rows_of(whole.path).size());
  merge_sweeps({s1.str(), s0.str()}, merged.str(), {});
  std::vector<ResultRow> a = rows_of(merged.path), b = rows_of(whole.path);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(build_key(a[i]), build_key(b[i])) << "row " << i << " out of plan order";
  EXPECT_EQ(untimed(a), untimed(b));

  // Rows of another host are refused unless asked for.
  std::vector<ResultRow> other = rows_of(s1.path);
  for (ResultRow& r : other) r.set("host", std::string("elsewhere"));
  write_results((s1.path / "results.csv").string(), other);
  test::TempDir refused;
  EXPECT_THROW(merge_sweeps({s0.str(), s1.str()}, refused.str(), {}), Error);
  EXPECT_NO_THROW(merge_sweeps({s0.str(), s1.str()}, mixed.str(), {.mixed_hosts = true}));
  // The same build from two folders is refused.
  test::TempDir twice;
  EXPECT_THROW(merge_sweeps({s0.str(), whole.str()}, twice.str(), {.mixed_hosts = true}), Error);
}

TEST(Sweep, SegmentsPerCurveAndFitMemoryOfFindTheirTheta) {
  test::TempDir dir;
  json j = tiny_config(false);
  j["models"].erase(1);
  j["models"][0].erase("thetas");
  j["models"][0]["segments_per_curve"] = {1.5, 3};
  j["variants"] = {"woop-b",
                   {{"name", "quant-bt"}, {"fit_memory_of", "woop-b"}},
                   {{"name", "quant-bt"}, {"label", "quant-all"}, {"fit_memory_of", 1e6}},
                   {{"name", "quant-bt"}, {"label", "quant-share"}, {"fit_memory_of", "woop-b"}, {"fit_memory_share", 0.9}}};
  j["threads"] = {1};
  j["repetitions"] = 1;
  SweepConfig c = parse_sweep_config(j, dir.str() + "/tiny.json");
  run_sweep(c, {.out_dir = dir.str()});
  const std::vector<ResultRow> rows = rows_of(dir.path);
  ASSERT_EQ(rows.size(), plan_sweep(c).size() * 2);  // woop-b, 3 × (2 counts, 1 fit); 2 ray kinds
  const std::vector<Curve> curves = catmull_rom_curves(generate_hair(HairStyle::curly, 40, 2));
  const SegmentCounter counter(curves);
  uint64_t budget = 0;
  for (const ResultRow& r : rows)
    if (r.get("variant") == "woop-b") budget = std::stoull(r.get("mem_total"));
  ASSERT_GT(budget, 0u);
  std::set<std::string> fits;
  uint64_t full_fit_segments = 0, share_fit_segments = 0;
  for (const ResultRow& r : rows) {
    SCOPED_TRACE(build_key(r) + " " + r.get("ray_kind"));
    const std::string target = r.get("segments_per_curve"), fit = r.get("fit_memory_of");
    EXPECT_EQ(r.get("theta").empty(), r.get("variant") == "woop-b");
    EXPECT_EQ(r.get("agree_exact"), "1");
    if (!target.empty()) {
      ThetaForCount found = theta_for_segments_per_curve(counter, std::stod(target));
      EXPECT_EQ(r.get("theta"), theta_text(found.theta));
      EXPECT_EQ(r.get("segments"), std::to_string(found.segments));
      EXPECT_EQ(fit, "");
    }
    if (fit.empty()) continue;
    fits.insert(r.get("variant") + " " + fit);
    EXPECT_EQ(target, "");
    EXPECT_EQ(std::stoull(r.get("segments")), counter.count(std::stof(r.get("theta"))));
    if (fit == "woop-b") {
      EXPECT_LE(std::stoull(r.get("mem_total")), budget);
      EXPECT_GT(std::stoull(r.get("segments")), curves.size()) << "quant-bt fits woop-b's memory with some subdivision";
      full_fit_segments = std::stoull(r.get("segments"));
    } else if (fit == "0.9*woop-b") {
      EXPECT_LE(double(std::stoull(r.get("mem_total"))), 0.9 * double(budget));
      share_fit_segments = std::stoull(r.get("segments"));
    } else {
      EXPECT_EQ(fit, "1000000.0MB");
      EXPECT_EQ(std::stoull(r.get("segments")), counter.finest_count()) << "a budget every θ meets: the finest";
    }
  }
  EXPECT_EQ(fits, (std::set<std::string>{"quant-bt woop-b", "quant-all 1000000.0MB", "quant-share 0.9*woop-b"}));
  EXPECT_LT(share_fit_segments, full_fit_segments) << "a smaller budget, a coarser θ";
  // Found θ resume by their targets: nothing is left to run.
  run_sweep(c, {.out_dir = dir.str(), .resume = true});
  EXPECT_EQ(rows_of(dir.path).size(), rows.size());

  // A budget no θ meets names the coarsest θ's memory.
  test::TempDir small;
  j["variants"][2]["fit_memory_of"] = 1e-6;
  try {
    run_sweep(parse_sweep_config(j, small.str() + "/tiny.json"), {.out_dir = small.str()});
    ADD_FAILURE() << "a budget of 1 byte was met";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("variants[2] (quant-all) on curly-t: no θ fits fit_memory_of 1e-06MB (0.00 MB): "
                                         "the coarsest θ="),
              std::string::npos)
        << e.what();
  }
}

// The summary's ratios are to the variant timed beside every other when the
// sweep pairs one (paired_with), else to Woop(B).
TEST(SweepSummary, RatiosAreToThePairedVariantElseToWoopB) {
  auto row = [](const std::string& variant, double mrps, const std::string& paired) {
    ResultRow r;
    for (auto [k, v] : {std::pair{"model", "m"}, {"ray_kind", "coherent"}, {"threads", "2"}, {"agree_rate", "1"}})
      r.set(k, std::string(v));
    r.set("variant", variant);
    r.set("mem_total", uint64_t(1000000));
    r.set("mrps", mrps);
    r.set("paired_variant", paired);
    return r;
  };
  const std::string paired = summary_table({row("embree", 2.0, ""), row("woop-b", 1.0, "embree"),
                                            row("quant-bt", 3.0, "embree")});
  EXPECT_NE(paired.find("relative to embree"), std::string::npos) << paired;
  EXPECT_NE(paired.find("| 3.00 | 1.50 |"), std::string::npos) << paired;
  const std::string unpaired = summary_table({row("woop-b", 1.0, ""), row("quant-bt", 3.0, "")});
  EXPECT_NE(unpaired.find("relative to woop-b"), std::string::npos) << unpaired;
  EXPECT_NE(unpaired.find("| 3.00 | 3.00 |"), std::string::npos) << unpaired;
}

TEST(ResultsFile, ReadsFilesWrittenBeforeTheLaterColumns) {
  test::TempFile f(".csv");
  ResultRow r;
  r.set("model", std::string("m"));
  r.set("theta", std::string("0.05"));
  r.set("host", std::string("h"));
  std::ofstream out(f.str());
  std::string header, cells;
  for (size_t i = 0; i < result_columns().size(); ++i) {
    const std::string& c = result_columns()[i];
    if (c == "segments_per_curve" || c == "fit_memory_of" || c == "traces") continue;
    header += (header.empty() ? "" : ",") + c;
    cells += (i ? "," : "") + r.cells()[i];
  }
  out << header << "\n" << cells << "\n";
  out.close();
  std::vector<ResultRow> back = read_results(f.str());
  ASSERT_EQ(back.size(), 1u);
  r.set("traces", std::string("1"));  // a pass was then one trace
  EXPECT_EQ(back[0].cells(), r.cells());
  EXPECT_EQ(build_key(back[0]), "m||0.05");
}

TEST(ResultsFile, QuotedFieldsRoundTrip) {
  test::TempFile f(".csv");
  ResultRow r;
  r.set("model", std::string("a,b \"c\""));
  r.set("options", std::string(R"({"hair_accel":"default","packets":false})"));
  r.set("mrps", 1.25);
  write_results(f.str(), {r, r});
  std::vector<ResultRow> back = read_results(f.str());
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].cells(), r.cells());
  std::ofstream(f.str(), std::ios::app) << "x,y\n";
  EXPECT_THROW(read_results(f.str()), Error);
}

}  // namespace
}  // namespace hb

// Sweep configs: every error names the file and the JSON path; defaults fill
// in from the one key table; configs/README.md is that table; the shipped
// configs parse.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "harness/sweep/config.h"
#include "harness/sweep/results_writer.h"
#include "harness/sweep/runner.h"

namespace hb {
namespace {

using nlohmann::json;

json minimal() {
  return json::parse(R"({
    "models": [{"name": "a", "generate": {"style": "curly", "strands": 10}, "thetas": [0.05, 0.025]},
               {"name": "b", "generate": {"style": "fur", "strands": 10}, "thetas": [0.1]}],
    "variants": ["aabb-b", "quant-bt", {"name": "embree", "hair_accel": "bvh4obb.virtualcurve4v"}]
  })");
}

/// The message of the hb::Error that parsing j throws ("" if none).
std::string error_of(const json& j) {
  try {
    parse_sweep_config(j, "/cfg/test.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(SweepConfig, DefaultsFromTheKeyTable) {
  SweepConfig c = parse_sweep_config(minimal(), "/cfg/test.json");
  EXPECT_EQ(c.name, "test");
  EXPECT_EQ(c.timing.repetitions, 5u);
  EXPECT_EQ(c.timing.warmup, 1u);
  EXPECT_EQ(c.timing.min_pass_seconds, 0.0);
  EXPECT_EQ(c.levels, 3u);
  EXPECT_EQ(c.leaf_size, 4u);
  EXPECT_EQ(c.variants[1].leaf_size, 4u);  // the sweep's
  EXPECT_EQ(c.as_run["variants"][1]["leaf_size"], 4);
  ASSERT_TRUE(c.coherent && c.incoherent);
  EXPECT_EQ(c.coherent->width, 1024u);
  EXPECT_EQ(c.incoherent->width, 1024u);  // follows coherent
  EXPECT_EQ(c.threads, std::vector<unsigned>{0});
  EXPECT_EQ(c.reference, "aabb-b");
  EXPECT_EQ(c.models[0].style, "curly");
  EXPECT_EQ(c.variants[2].label, "embree");
  EXPECT_EQ(c.variants[2].options["hair_accel"], "bvh4obb.virtualcurve4v");
  EXPECT_EQ(c.variants[2].options["packets"], false);  // declared default filled in
  EXPECT_EQ(c.as_run["repetitions"], 5);
  EXPECT_EQ(c.as_run["models"][1]["generate"]["seed"], 1);
}

TEST(SweepConfig, AVariantMayHaveItsOwnLeafSize) {
  json j = minimal();
  j["leaf_size"] = 2;
  j["variants"].push_back({{"name", "quant-bt"}, {"label", "quant-bt-1"}, {"leaf_size", 1}});
  SweepConfig c = parse_sweep_config(j, "/cfg/test.json");
  EXPECT_EQ(c.variants[1].leaf_size, 2u);
  EXPECT_EQ(c.variants[3].leaf_size, 1u);
  EXPECT_EQ(c.as_run["variants"][3]["leaf_size"], 1);
  // What meta.json records reads back to the same plan.
  SweepConfig again = parse_sweep_config(c.as_run, "/cfg/test.json");
  EXPECT_EQ(again.variants[1].leaf_size, 2u);
  EXPECT_EQ(again.variants[3].leaf_size, 1u);
}

TEST(SweepConfig, ErrorsNameTheJsonPath) {
  struct Case {
    std::function<void(json&)> edit;
    std::string expected;
  };
  std::vector<Case> cases = {
      {[](json& j) { j["models"][1]["colour"] = 1; }, "/cfg/test.json: models[1].colour: unknown key"},
      {[](json& j) { j["models"][0]["thetas"][1] = -0.5; }, "models[0].thetas[1]: θ must be > 0"},
      {[](json& j) { j["models"][0]["thetas"][1] = 0; }, "models[0].thetas[1]: θ must be > 0"},
      {[](json& j) { j["models"][0]["thetas"][1] = "small"; }, "models[0].thetas[1]: expected numbers"},
      {[](json& j) { j["models"][0]["thetas"] = json::array(); }, "models[0].thetas: empty"},
      {[](json& j) { j["variants"][1] = "quant-xt"; }, "variants[1].name: unknown variant 'quant-xt'"},
      {[](json& j) { j["variants"][2]["hair_accel"] = 3; }, "variants[2].hair_accel: expected string"},
      {[](json& j) { j["variants"][2]["speed"] = true; }, "variants[2].speed: unknown key"},
      {[](json& j) { j["variants"][1] = {{"name", "quant-bt"}, {"width", "8"}}; }, "variants[1].width: expected integer"},
      {[](json& j) { j["variants"][1] = {{"name", "quant-bt"}, {"width", 6}}; }, "variants[1].width: must be one of 4, 8, got 6"},
      {[](json& j) { j["variants"][1] = {{"name", "woop-b"}, {"leaf", "cubes"}}; }, "variants[1].leaf: must be one of \"refs\", \"boxes\", \"obbs\""},
      {[](json& j) { j["variants"].push_back("aabb-b"); }, "variants[3]: label 'aabb-b' is also variants[0]'s"},
      {[](json& j) { j["variants"][1] = {{"name", "quant-bt"}, {"leaf_size", 0}}; }, "variants[1].leaf_size: must be 1-16"},
      {[](json& j) { j["variants"][1] = {{"name", "quant-bt"}, {"leaf_size", 17}}; }, "variants[1].leaf_size: must be 1-16"},
      {[](json& j) { j["repetitions"] = "5"; }, "repetitions: expected integer"},
      {[](json& j) { j["repetitions"] = 0; }, "repetitions: must be at least 1"},
      {[](json& j) { j["min_pass_seconds"] = -0.1; }, "min_pass_seconds: must be in [0, 60] seconds, got -0.1"},
      {[](json& j) { j["min_pass_seconds"] = "1"; }, "min_pass_seconds: expected number"},
      {[](json& j) { j["threads"] = {2, -1}; }, "threads[1]: expected non-negative integers"},
      {[](json& j) { j["rays"] = {{"coherent", {{"width", 0}}}}; }, "rays.coherent: width and height must be at least 1"},
      {[](json& j) { j["rays"] = {{"incoherent", {{"fov", 3}}}}; }, "rays.incoherent.fov: unknown key"},
      {[](json& j) { j["models"][0]["generate"]["style"] = "afro"; }, "models[0].generate.style: unknown hair style"},
      {[](json& j) { j["models"][0]["file"] = "x.hair"; }, "models[0]: give exactly one of"},
      {[](json& j) { j["models"][1].erase("generate"); j["models"][1]["file"] = "missing.tfx"; },
       "models[1].file: no such file: /cfg/missing.tfx"},
      {[](json& j) { j["models"][1]["name"] = "a"; }, "models[1].name: 'a' is also models[0]'s name"},
      {[](json& j) { j.erase("models"); }, "models: missing (required)"},
      {[](json& j) { j["reference"] = "woop-b"; }, "reference: 'woop-b' is not the label"},
      {[](json& j) { j["paired_with"] = "woop-b"; }, "paired_with: 'woop-b' is not the label"},
      {[](json& j) { j["paired_with"] = "quant-bt"; }, "paired_with: 'quant-bt' is built per θ"},
      {[](json& j) { j["models"][0]["segments_per_curve"] = {2.0}; },
       "models[0]: give one of \"thetas\" and \"segments_per_curve\", not both"},
      {[](json& j) { j["models"][0].erase("thetas"); }, "models[0].thetas: empty, and no \"segments_per_curve\""},
      {[](json& j) { j["models"][0].erase("thetas"); j["models"][0]["segments_per_curve"] = {2, 0.5}; },
       "models[0].segments_per_curve[1]: must be ≥ 1"},
      {[](json& j) { j["models"][0].erase("thetas"); j["models"][0]["segments_per_curve"] = {2, 2.0}; },
       "models[0].segments_per_curve[1]: 2.0 is listed twice"},
      {[](json& j) { j["models"][0].erase("thetas"); j["models"][0]["segments_per_curve"] = "2"; },
       "models[0].segments_per_curve: expected a list of numbers"},
      {[](json& j) { j["variants"][1] = {{"name", "quant-bt"}, {"fit_memory_of", "embree-x"}}; },
       "variants[1].fit_memory_of: 'embree-x' is not the label of a variant in this config"},
      {[](json& j) { j["variants"][0] = {{"name", "aabb-b"}, {"fit_memory_of", "embree"}}; },
       "variants[0].fit_memory_of: aabb-b is not built per θ"},
      {[](json& j) { j["variants"][1] = {{"name", "quant-bt"}, {"fit_memory_of", "quant-bt"}}; },
       "variants[1].fit_memory_of: 'quant-bt' is built per θ"},
      {[](json& j) { j["variants"][1] = {{"name", "quant-bt"}, {"fit_memory_of", -3}}; },
       "variants[1].fit_memory_of: a budget in MB must be > 0"},
      {[](json& j) { j["variants"][1] = {{"name", "quant-bt"}, {"fit_memory_of", true}}; },
       "variants[1].fit_memory_of: expected string or number"},
      {[](json& j) { j["variants"][1] = {{"name", "quant-bt"}, {"fit_memory_of", 45.0}, {"fit_memory_share", 0.5}}; },
       "variants[1].fit_memory_share: needs fit_memory_of naming a variant"},
      {[](json& j) { j["variants"][1] = {{"name", "quant-bt"}, {"fit_memory_share", 0.5}}; },
       "variants[1].fit_memory_share: needs fit_memory_of naming a variant"},
      {[](json& j) { j["variants"][1] = {{"name", "quant-bt"}, {"fit_memory_of", "embree"}, {"fit_memory_share", 1.5}}; },
       "variants[1].fit_memory_share: must be in (0, 1], got 1.5"},
      {[](json& j) { j["variants"][1] = {{"name", "quant-bt"}, {"fit_memory_of", "embree"}, {"fit_memory_share", "half"}}; },
       "variants[1].fit_memory_share: expected number"},
      {[](json& j) { j["models"][0]["up_axis"] = "x"; }, "models[0].up_axis: unknown up axis 'x'; known: y, z"},
      {[](json& j) { j["models"][0]["front"] = "z"; }, "models[0].front: unknown side 'z'"},
      {[](json& j) { j["models"][0]["front"] = "-y"; }, "models[0].front: '-y' is along up_axis"},
      {[](json& j) { j["models"][0]["camera"] = {{"eye", {1, 2}}}; }, "models[0].camera.eye: expected three numbers"},
      {[](json& j) { j["models"][0]["camera"] = {{"up", {1, "a", 2}}}; }, "models[0].camera.up[1]: expected numbers"},
      {[](json& j) { j["models"][0]["camera"] = {{"up", {0, 0, 0}}}; }, "models[0].camera.up: must not be zero"},
      {[](json& j) { j["models"][0]["camera"] = {{"fov", 180}}; }, "models[0].camera.fov: must lie in (0, 180)"},
      {[](json& j) { j["models"][0]["camera"] = {{"eye", {1, 2, 3}}, {"look_at", {1, 2, 3}}}; },
       "models[0].camera.eye: is the point look_at names"},
      {[](json& j) { j["models"][1]["camera"] = {{"zoom", 2}}; }, "models[1].camera.zoom: unknown key"},
  };
  for (const Case& c : cases) {
    json j = minimal();
    c.edit(j);
    std::string msg = error_of(j);
    EXPECT_NE(msg.find(c.expected), std::string::npos) << "expected \"" << c.expected << "\" in \"" << msg << "\"";
  }
}

TEST(SweepConfig, AModelNamesItsUpAxisFrontAndCamera) {
  json j = minimal();
  j["models"][0]["up_axis"] = "z";
  j["models"][0]["front"] = "-x";
  j["models"][1]["camera"] = {{"eye", {1, 2, 3}}, {"up", {0, 0, 1}}, {"fov", 25}};
  SweepConfig c = parse_sweep_config(j, "/cfg/test.json");
  EXPECT_EQ(c.models[0].camera.up_axis, UpAxis::z);
  EXPECT_EQ(c.models[0].camera.front, Vec3f(-1, 0, 0));
  EXPECT_FALSE(c.models[0].camera.eye);
  EXPECT_EQ(c.models[1].camera.up_axis, UpAxis::y);
  EXPECT_FALSE(c.models[1].camera.front);
  EXPECT_EQ(c.models[1].camera.eye, Vec3f(1, 2, 3));
  EXPECT_FALSE(c.models[1].camera.look_at);
  EXPECT_EQ(c.models[1].camera.up, Vec3f(0, 0, 1));
  EXPECT_EQ(c.models[1].camera.fov_deg, 25.0f);
  // What was given is in the as-run config, and it parses to the same again.
  EXPECT_EQ(c.as_run["models"][0]["up_axis"], "z");
  EXPECT_EQ(c.as_run["models"][1]["camera"]["fov"], 25);
  EXPECT_TRUE(c.as_run["models"][1]["camera"]["look_at"].is_null());
  SweepConfig again = parse_sweep_config(c.as_run, "/cfg/test.json");
  EXPECT_EQ(again.models[1].camera.eye, c.models[1].camera.eye);
  EXPECT_EQ(again.models[0].camera.front, c.models[0].camera.front);
}

TEST(SweepConfig, CameraKeysLeftOutStayOutOfTheAsRunConfig) {
  // So the results of configs written before these keys stay resumable and mergeable.
  SweepConfig c = parse_sweep_config(minimal(), "/cfg/test.json");
  for (const json& m : c.as_run["models"])
    for (const char* key : {"up_axis", "front", "camera"}) EXPECT_FALSE(m.contains(key)) << key;
  EXPECT_FALSE(c.as_run.contains("min_pass_seconds"));  // a top-level key as late
  json stated = minimal();
  stated["min_pass_seconds"] = 0;  // the default, stated: as if left out
  EXPECT_EQ(parse_sweep_config(stated, "/cfg/test.json").as_run, c.as_run);
  stated["min_pass_seconds"] = 0.1;
  EXPECT_EQ(parse_sweep_config(stated, "/cfg/test.json").as_run["min_pass_seconds"], 0.1);
  EXPECT_EQ(c.models[0].camera.up_axis, UpAxis::y);
  EXPECT_FALSE(c.models[0].camera.front || c.models[0].camera.eye || c.models[0].camera.look_at ||
               c.models[0].camera.up);
  EXPECT_EQ(c.models[0].camera.fov_deg, 40.0f);
}

TEST(SweepConfig, MergeReadsThePlanWithoutTheModelFiles) {
  json j = minimal();
  j["models"][1].erase("generate");
  j["models"][1]["file"] = "missing.tfx";
  j["models"][1]["radius"] = 0.01;
  EXPECT_THROW(parse_sweep_config(j, "/cfg/test.json"), Error);
  SweepConfig c = parse_sweep_config(j, "/cfg/test.json", ModelFiles::unchecked);
  EXPECT_EQ(c.models[1].file, "/cfg/missing.tfx");
  EXPECT_EQ(plan_sweep(c).size(), 1u + 2 + 1 + 1 + 1 + 1) << "B and Embree once per model, quant-bt once per θ";
}

TEST(SweepConfig, ReadmeIsTheKeyTable) {
  std::ifstream in(std::string(HB_SOURCE_DIR) + "/configs/README.md");
  ASSERT_TRUE(in) << "configs/README.md is missing";
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find(config_keys_markdown()), std::string::npos)
      << "configs/README.md lacks the current key tables: paste `hairbench sweep --keys` into it";
}

TEST(SweepConfig, ShippedConfigsParse) {
  for (const char* name : {"quick.json", "paper.json", "bench.json", "paper-scale.json", "ablations-build-size.json"}) {
    std::string path = std::string(HB_SOURCE_DIR) + "/configs/" + name;
    if (!std::filesystem::exists(path)) continue;
    EXPECT_NO_THROW(read_sweep_config(path)) << path;
  }
  // Those of the real grooms, whose files (../shared/data) a checkout may lack: their keys only.
  for (const char* name : {"paper-real.json", "ablations.json", "bench-options.json", "thread-scaling.json"}) {
    std::string path = std::string(HB_SOURCE_DIR) + "/configs/" + name;
    std::ifstream in(path);
    ASSERT_TRUE(in) << path;
    EXPECT_NO_THROW(parse_sweep_config(json::parse(in), path, ModelFiles::unchecked)) << path;
  }
  EXPECT_NO_THROW(read_sweep_config(std::string(HB_SOURCE_DIR) + "/configs/quick.json"));
}

TEST(SweepConfig, NewKeysLeftOutLeaveAsRunAsBefore) {
  // meta.json's config of a sweep without them is what --resume compares.
  SweepConfig c = parse_sweep_config(minimal(), "/cfg/test.json");
  EXPECT_FALSE(c.as_run["models"][0].contains("segments_per_curve"));
  EXPECT_FALSE(c.as_run["variants"][1].contains("fit_memory_of"));
  // Variant options newer than kept results too, at their defaults; given, they are recorded.
  EXPECT_FALSE(c.as_run["variants"][1].contains("cull") || c.as_run["variants"][1].contains("sah"));
  EXPECT_TRUE(c.as_run["variants"][1].contains("leaf"));
  json later = minimal();
  later["variants"][1] = {{"name", "quant-bt"}, {"cull", "off"}};
  EXPECT_EQ(parse_sweep_config(later, "/cfg/test.json").as_run["variants"][1]["cull"], "off");
  json j = minimal();
  j["models"][0].erase("thetas");
  j["models"][0]["segments_per_curve"] = {1.5, 3};
  j["variants"][1] = {{"name", "quant-bt"}, {"fit_memory_of", "embree"}};
  j["variants"].push_back({{"name", "quant-bt"}, {"label", "quant-45"}, {"fit_memory_of", 45.0}});
  c = parse_sweep_config(j, "/cfg/test.json");
  EXPECT_EQ(c.models[0].segments_per_curve, (std::vector<double>{1.5, 3}));
  EXPECT_EQ(c.variants[1].fit_memory_of, "embree");
  EXPECT_EQ(c.variants[3].fit_memory_of, "45.0MB");
  EXPECT_EQ(c.variants[3].fit_memory_mb, 45.0);
  j["variants"].push_back({{"name", "quant-bt"}, {"label", "quant-70"}, {"fit_memory_of", "embree"}, {"fit_memory_share", 0.7}});
  c = parse_sweep_config(j, "/cfg/test.json");
  EXPECT_EQ(c.variants[4].fit_memory_of, "0.7*embree");
  EXPECT_EQ(c.variants[4].fit_memory_label, "embree");
  EXPECT_EQ(c.variants[4].fit_memory_share, 0.7);
  // Where every variant built per θ is fitted, a model needs no θ of its own.
  json fitted = minimal();
  fitted["models"][0].erase("thetas");
  fitted["variants"][1] = {{"name", "quant-bt"}, {"fit_memory_of", "embree"}};
  const std::vector<SweepJob> plan = plan_sweep(parse_sweep_config(fitted, "/cfg/test.json"));
  EXPECT_EQ(std::count_if(plan.begin(), plan.end(), [](const SweepJob& j) { return j.model == 0; }), 3)
      << "aabb-b, embree, and quant-bt fitted";
  EXPECT_EQ(parse_sweep_config(c.as_run, "/cfg/test.json").as_run, c.as_run);
}

TEST(SweepPlan, CommittedResultsAreTheirConfigsPlan) {
  // scripts/bench's committed rounds read, and their builds keep the keys of
  // today's plan (--resume, merge); older files lack later columns (tested apart).
  std::vector<std::string> rounds;
  for (const auto& e : std::filesystem::directory_iterator(std::string(HB_SOURCE_DIR) + "/results/bench"))
    if (e.path().filename().string().starts_with("round-")) rounds.push_back("bench/" + e.path().filename().string());
  ASSERT_FALSE(rounds.empty()) << "results/bench holds scripts/bench's rounds";
  for (const std::string& name : rounds) {
    const std::string dir = std::string(HB_SOURCE_DIR) + "/results/" + name;
    ASSERT_TRUE(std::filesystem::exists(dir + "/results.csv")) << dir;
    std::ifstream in(dir + "/meta.json");
    const json as_run = json::parse(in)["config"];
    SweepConfig c = parse_sweep_config(as_run, dir + "/config.json", ModelFiles::unchecked);
    EXPECT_EQ(c.as_run, as_run) << name << ": --resume would refuse its folder";
    std::set<std::string> planned, found;
    for (const SweepJob& j : plan_sweep(c)) planned.insert(j.key(c));
    for (const ResultRow& r : read_results(dir + "/results.csv")) found.insert(build_key(r));
    EXPECT_EQ(found, planned) << name;
  }
}

TEST(SweepPlan, FoundThetasAreKnownByTheirTargetAndFitsComeLast) {
  json j = minimal();
  j["models"][0].erase("thetas");
  j["models"][0]["segments_per_curve"] = {1.5, 3};
  j["variants"][1] = {{"name", "quant-bt"}, {"fit_memory_of", "embree"}};
  SweepConfig c = parse_sweep_config(j, "/cfg/test.json");
  std::vector<std::string> keys;
  for (const SweepJob& job : plan_sweep(c)) keys.push_back(job.key(c));
  EXPECT_EQ(keys, (std::vector<std::string>{
                      "a|aabb-b|", "a|quant-bt|segments_per_curve=1.5", "a|quant-bt|segments_per_curve=3", "a|embree|",
                      "a|quant-bt|fit_memory_of=embree", "b|aabb-b|", "b|quant-bt|0.1", "b|embree|",
                      "b|quant-bt|fit_memory_of=embree"}));
}

TEST(SweepPlan, BOnceThetaPerThetaAndShardsPartition) {
  SweepConfig c = parse_sweep_config(minimal(), "/cfg/test.json");
  std::vector<SweepJob> plan = plan_sweep(c);
  // a: aabb-b, quant-bt × 2, embree; b: aabb-b, quant-bt × 1, embree.
  ASSERT_EQ(plan.size(), 7u);
  EXPECT_FALSE(std::isfinite(plan[0].theta));
  EXPECT_EQ(plan[1].theta, 0.05f);
  EXPECT_EQ(plan[1].key(c), "a|quant-bt|0.05");
  for (unsigned n : {1u, 2u, 3u, 8u}) {
    std::multiset<std::string> seen;
    for (unsigned k = 0; k < n; ++k)
      for (const SweepJob& j : shard_of(plan, k, n)) seen.insert(j.key(c));
    ASSERT_EQ(seen.size(), plan.size()) << n << " shards";
    for (const SweepJob& j : plan) EXPECT_EQ(seen.count(j.key(c)), 1u);
  }
  EXPECT_THROW(shard_of(plan, 2, 2), Error);
}

}  // namespace
}  // namespace hb

#include "harness/sweep/merge.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "harness/sweep/results_writer.h"
#include "harness/sweep/runner.h"

namespace hb {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {
json read_meta(const std::string& dir) {
  fs::path p = fs::path(dir) / "meta.json";
  std::ifstream in(p);
  if (!in) throw Error(dir + ": no meta.json: not a sweep folder");
  try {
    return json::parse(in);
  } catch (const json::parse_error& e) {
    throw Error(p.string() + ": not valid JSON (" + e.what() + ")");
  }
}

/// The build keys of the config in meta.json, in the sweep's order: the
/// sweep's own plan, parsed without needing the model files here.
std::vector<std::string> planned_keys(const json& config, const std::string& source) {
  SweepConfig c = parse_sweep_config(config, source, ModelFiles::unchecked);
  std::vector<std::string> keys;
  for (const SweepJob& j : plan_sweep(c)) keys.push_back(j.key(c));
  return keys;
}
}  // namespace

std::string merge_sweeps(const std::vector<std::string>& dirs, const std::string& out, const MergeOptions& options) {
  if (dirs.empty()) throw Error("merge: give at least one results folder");
  if (fs::exists(out)) throw Error(out + ": already exists; merge into a new folder");
  std::vector<json> metas;
  std::vector<ResultRow> rows;
  std::map<std::string, std::string> owner;  // build key → folder
  std::set<std::string> hosts;
  for (const std::string& dir : dirs) {
    json meta = read_meta(dir);
    if (!metas.empty() && meta.value("config", json()) != metas.front().value("config", json()))
      throw Error(dir + ": its config (meta.json \"config\") differs from " + dirs.front() + "'s; only shards of one config merge");
    for (ResultRow& r : read_results((fs::path(dir) / "results.csv").string())) {
      std::string key = build_key(r);
      auto [it, fresh] = owner.emplace(key, dir);
      if (!fresh && it->second != dir)
        throw Error(dir + ": build " + key + " is also in " + it->second + "; each build must come from one folder");
      hosts.insert(r.get("host"));
      rows.push_back(std::move(r));
    }
    metas.push_back(std::move(meta));
  }
  if (hosts.size() > 1 && !options.mixed_hosts) {
    std::string list;
    for (const std::string& h : hosts) list += (list.empty() ? "" : ", ") + h;
    throw Error("merge: rows come from different hosts (" + list +
                "): timings of different machines do not compare; pass --mixed-hosts to merge anyway");
  }

  std::vector<std::string> plan = planned_keys(metas.front().at("config"), (fs::path(dirs.front()) / "meta.json").string());
  std::map<std::string, size_t> order;
  for (size_t i = 0; i < plan.size(); ++i) order[plan[i]] = i;
  std::stable_sort(rows.begin(), rows.end(), [&](const ResultRow& a, const ResultRow& b) {
    return order[build_key(a)] < order[build_key(b)];
  });

  json meta = metas.front();
  meta.erase("runs");
  meta["shard"] = nullptr;
  meta["merged_from"] = json::array();
  for (size_t i = 0; i < dirs.size(); ++i) {
    json m = metas[i];
    m.erase("config");
    m["folder"] = dirs[i];
    meta["merged_from"].push_back(m);
    if (m.value("start", std::string()) < meta.value("start", std::string())) meta["start"] = m["start"];
    if (m["end"].is_string() && (!meta["end"].is_string() || m["end"].get<std::string>() > meta["end"].get<std::string>()))
      meta["end"] = m["end"];
  }
  fs::create_directories(out);
  write_results((fs::path(out) / "results.csv").string(), rows);
  write_file_atomically((fs::path(out) / "meta.json").string(), meta.dump(2) + "\n");
  write_file_atomically((fs::path(out) / "summary.md").string(), summary_table(rows));
  for (const std::string& dir : dirs)
    for (const char* sub : {"heatmaps", "renders"})
      if (fs::exists(fs::path(dir) / sub))
        fs::copy(fs::path(dir) / sub, fs::path(out) / sub, fs::copy_options::recursive | fs::copy_options::skip_existing);

  std::vector<std::string> missing;
  for (const std::string& k : plan)
    if (!owner.count(k)) missing.push_back(k);
  std::string note = "merged " + std::to_string(owner.size()) + " of " + std::to_string(plan.size()) + " builds (" +
                     std::to_string(rows.size()) + " rows) into " + out;
  if (!missing.empty()) {
    note += "; missing " + std::to_string(missing.size()) + ", e.g. " + missing.front() + " (model|variant|θ)";
  }
  return note;
}

}  // namespace hb

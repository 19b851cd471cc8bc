// Joining the folders of a sharded sweep (or of sweeps of one config run on
// several machines) into one results folder.
#pragma once

#include <string>
#include <vector>

namespace hb {

struct MergeOptions {
  bool mixed_hosts = false;  ///< allow rows of different hosts in one table
};

/// Reads each folder's results.csv and meta.json and writes out/results.csv
/// (rows in the config's build order), out/meta.json (the first folder's
/// provenance, the shards' metas under "merged_from", the earliest start and
/// latest end) and out/summary.md. Refuses folders of different configs, a
/// build present twice, rows of different hosts unless mixed_hosts, and an
/// existing `out`. Returns a line saying which builds of the plan are missing.
std::string merge_sweeps(const std::vector<std::string>& dirs, const std::string& out, const MergeOptions& options);

}  // namespace hb

// meta.json: where a sweep's numbers come from. The git commit of the source
// tree and whether it was dirty, the config as run, the CPU, the compiler and
// its flags, Embree's version and ISA, the OS, the host, start and end times.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace hb {

/// Everything about this machine and build that does not change during a run.
nlohmann::json provenance();

/// The source tree's git commit, whether it is dirty, and the commit's subject
/// (provenance()'s "git"), without the rest of provenance().
nlohmann::json git_provenance();

/// This machine's host name (the `host` column).
std::string host_name();

/// Local time now, ISO 8601 with offset.
std::string iso_time_now();

}  // namespace hb

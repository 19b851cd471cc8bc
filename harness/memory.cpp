#include "harness/memory.h"

#include <malloc.h>
#include <sys/resource.h>

#include <cmath>
#include <cstdio>
#include <fstream>

namespace hb {
namespace {

uint64_t kb_field(const char* file, const std::string& field) {
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(field, 0) == 0) return std::stoull(line.substr(field.size())) * 1024;  // "… kB"
  return 0;
}

uint64_t g_limit = 0;

}  // namespace

uint64_t status_bytes(const std::string& field) { return kb_field("/proc/self/status", field); }

void reset_peak_rss() {
  malloc_trim(0);
  std::ofstream("/proc/self/clear_refs") << "5";
}

uint64_t available_memory() { return kb_field("/proc/meminfo", "MemAvailable:"); }

uint64_t parse_memory_limit(const std::string& spec) {
  if (spec == "off" || spec == "0") return 0;
  if (spec == "auto") return uint64_t(double(available_memory()) * 0.95);
  size_t used = 0;
  double value = 0;
  try {
    value = std::stod(spec, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  std::string suffix = spec.substr(used);
  double scale = suffix.empty() ? 1.0
                 : suffix == "K" || suffix == "k" ? 1024.0
                 : suffix == "M" || suffix == "m" ? 1024.0 * 1024
                 : suffix == "G" || suffix == "g" ? 1024.0 * 1024 * 1024
                 : suffix == "T" || suffix == "t" ? 1024.0 * 1024 * 1024 * 1024
                                                  : -1.0;
  if (used == 0 || scale < 0 || !(value > 0) || !std::isfinite(value))
    throw Error("--mem-limit: '" + spec + "' is not a size (auto, off, or a number with K, M, G or T, e.g. 8G)");
  return uint64_t(value * scale);
}

bool memory_limit_supported() {
#if defined(__SANITIZE_ADDRESS__)
  return false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  return false;
#else
  return true;
#endif
#else
  return true;
#endif
}

void set_memory_limit(uint64_t bytes) {
  if (!memory_limit_supported()) return;
  rlimit r{};
  getrlimit(RLIMIT_DATA, &r);
  rlim_t want = bytes ? rlim_t(bytes) : RLIM_INFINITY;
  if (r.rlim_max != RLIM_INFINITY && (want == RLIM_INFINITY || want > r.rlim_max)) want = r.rlim_max;
  r.rlim_cur = want;
  if (setrlimit(RLIMIT_DATA, &r) != 0) throw Error("--mem-limit: setrlimit(RLIMIT_DATA) failed");
  g_limit = want == RLIM_INFINITY ? 0 : uint64_t(want);
}

uint64_t memory_limit() { return g_limit; }

std::string format_bytes(uint64_t bytes) {
  char buf[32];
  if (bytes < (1ull << 30))
    std::snprintf(buf, sizeof buf, "%.0f MiB", double(bytes) / (1024.0 * 1024));
  else
    std::snprintf(buf, sizeof buf, "%.1f GiB", double(bytes) / (1024.0 * 1024 * 1024));
  return buf;
}

std::string out_of_memory_message(const std::string& doing) {
  std::string s = "out of memory";
  if (!doing.empty()) s += " while " + doing;
  if (g_limit)
    s += " (memory limit " + format_bytes(g_limit) + "; the default is 95 % of the memory available at start, "
         "--mem-limit sets it). Use a smaller model, fewer θ or a machine with more memory; "
         "README \"Limits\" lists the largest model each variant builds.";
  else
    s += " (no memory limit set)";
  return s;
}

}  // namespace hb

#include "harness/sweep/provenance.h"

#include <sys/utsname.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <thread>

#include <tbb/info.h>

#include "core/bvh/huge_pages.h"
#include "core/bvh/leaf_boxes16.h"
#include "variants/embree.h"

namespace hb {

namespace {

/// stdout of a shell command, trailing newline removed; empty if it fails.
std::string run(const std::string& cmd) {
  std::string out;
  FILE* p = ::popen((cmd + " 2>/dev/null").c_str(), "r");
  if (!p) return out;
  std::array<char, 4096> buf;
  for (size_t n; (n = std::fread(buf.data(), 1, buf.size(), p)) > 0;) out.append(buf.data(), n);
  int status = ::pclose(p);
  if (status != 0) return {};
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

/// The value of the first "key : value" line of /proc/cpuinfo whose key is
/// exactly `key` ("model" is not "model name").
std::string cpuinfo(const std::string& key) {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(key, 0) != 0) continue;
    size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    if (line.find_first_not_of(" \t", key.size()) != colon) continue;
    size_t start = line.find_first_not_of(' ', colon + 1);
    return start == std::string::npos ? std::string() : line.substr(start);
  }
  return {};
}

}  // namespace

nlohmann::json git_provenance() {
  std::string dir = HB_SOURCE_DIR;
  std::string commit = run("git -C '" + dir + "' rev-parse HEAD");
  // The commit names the source; the checkout's path on this machine would make
  // meta.json differ between clones of the same commit, so it is not recorded.
  if (commit.empty()) return {{"commit", nullptr}, {"dirty", nullptr}};
  // results/ is what sweeps write (the documented regeneration commands
  // replace committed result folders): it is output, not source.
  std::string status = run("git -C '" + dir + "' status --porcelain --untracked-files=no -- . ':!results'");
  return {{"commit", commit}, {"dirty", !status.empty()},
          {"describe", run("git -C '" + dir + "' log -1 --format=%s")}};
}

namespace {

#ifdef __clang__
constexpr const char* kCompiler = "clang " __VERSION__;
#else
constexpr const char* kCompiler = "GCC " __VERSION__;
#endif

}  // namespace

std::string host_name() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

std::string iso_time_now() {
  std::time_t now = std::time(nullptr);
  std::tm tm{};
  ::localtime_r(&now, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S%z", &tm);
  return buf;
}

nlohmann::json provenance() {
  utsname u{};
  ::uname(&u);
  return {
      {"git", git_provenance()},
      {"host", host_name()},
      // Two hosts may share a model name ("AMD EPYC") and differ in speed by 2x:
      // family, model and stepping tell their generations apart.
      {"cpu", {{"model", cpuinfo("model name")},
               {"family", cpuinfo("cpu family")},
               {"model_number", cpuinfo("model")},
               {"stepping", cpuinfo("stepping")},
               {"flags", cpuinfo("flags")},
               {"cores", std::thread::hardware_concurrency()},
               {"tbb_concurrency", tbb::info::default_concurrency()}}},
      {"compiler", {{"version", kCompiler}, {"build_type", HB_BUILD_TYPE}, {"flags", HB_CXX_FLAGS}}},
      // What "kernel": "simd" runs here for leaves of more than 8: 16 AVX-512 lanes or 8 AVX2 ones.
      {"leaf_test_lanes", have_leaf_tests16() ? 16 : 8},
      {"embree", embree_library_info()},
      // Page size changes speed at the paper's scale: what was asked, and the kernel's policy.
      {"huge_pages", {{"asked", huge_pages_enabled()},
                      {"transparent_hugepage", transparent_hugepage_mode()}}},
      {"os", {{"sysname", u.sysname}, {"release", u.release}, {"version", u.version}, {"machine", u.machine},
              {"pretty_name", run(". /etc/os-release && echo \"$PRETTY_NAME\"")}}},
  };
}

}  // namespace hb

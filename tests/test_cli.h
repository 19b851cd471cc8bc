// Running the hairbench command line from a test, in a folder of its own.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>

#include "tests/test_files.h"

namespace hb::test {

/// Runs `hairbench args`; returns its exit code and what it printed (stdout and stderr).
inline std::pair<int, std::string> run_cli(const std::string& args) {
  std::string cmd = std::string(HB_CLI) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 512> buf;
  while (size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), out};
}

/// A test with a folder of its own for the files a command writes.
class CliTest : public ::testing::Test {
 protected:
  TempDir dir;
  void SetUp() override { std::filesystem::create_directories(dir.path); }
  std::string file(const std::string& name) const { return (dir.path / name).string(); }
};

}  // namespace hb::test

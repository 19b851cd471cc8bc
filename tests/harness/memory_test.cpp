// The memory limit: sizes parse or fail with a clear message, and a command
// that needs more than the limit stops with the out-of-memory message and
// exit code 3 instead of being killed by the kernel.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <tuple>

#include "harness/memory.h"
#include "tests/test_cli.h"
#include "tests/test_files.h"

namespace hb {
namespace {

TEST(MemoryLimit, ParsesSizesAndRefusesTheRest) {
  EXPECT_EQ(parse_memory_limit("8G"), 8ull << 30);
  EXPECT_EQ(parse_memory_limit("512M"), 512ull << 20);
  EXPECT_EQ(parse_memory_limit("1.5k"), 1536u);
  EXPECT_EQ(parse_memory_limit("4096"), 4096u);
  EXPECT_EQ(parse_memory_limit("off"), 0u);
  EXPECT_EQ(parse_memory_limit("0"), 0u);
  uint64_t available = available_memory();
  EXPECT_GT(available, 0u) << "MemAvailable should be readable on Linux";
  EXPECT_NEAR(double(parse_memory_limit("auto")), 0.95 * double(available), 0.05 * double(available));
  for (const char* bad : {"", "G", "8X", "-1G", "nan", "1e999", "8GB"}) {
    try {
      parse_memory_limit(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("--mem-limit"), std::string::npos) << e.what();
    }
  }
}

using test::run_cli;

TEST(MemoryLimit, PastTheLimitACommandStopsWithTheOutOfMemoryMessage) {
  if (!memory_limit_supported()) GTEST_SKIP() << "sanitizer builds cannot take a memory limit";
  test::TempDir dir;
  std::filesystem::create_directories(dir.path);
  std::string out = (dir.path / "fur.hair").string();
  // Three million fur strands need far more than 64 MiB.
  auto [code, text] = run_cli("--mem-limit 64M generate --style fur --strands 3000000 --out " + out);
  EXPECT_EQ(code, 3) << text;
  EXPECT_NE(text.find("out of memory"), std::string::npos) << text;
  EXPECT_NE(text.find("--mem-limit"), std::string::npos) << text;
  // The same limit after the subcommand, and a bad size.
  std::tie(code, text) = run_cli("generate --style fur --strands 3000000 --out " + out + " --mem-limit 64M");
  EXPECT_EQ(code, 3) << text;
  std::tie(code, text) = run_cli("--mem-limit lots generate --style fur --strands 10 --out " + out);
  EXPECT_EQ(code, 1) << text;
  EXPECT_NE(text.find("not a size"), std::string::npos) << text;
  // A small model fits.
  std::tie(code, text) = run_cli("--mem-limit 256M generate --style fur --strands 100 --out " + out);
  EXPECT_EQ(code, 0) << text;
}

}  // namespace
}  // namespace hb

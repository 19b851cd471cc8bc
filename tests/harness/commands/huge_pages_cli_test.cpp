// `hairbench --huge-pages`: on and off trace the same hits, for a model whose
// arrays span several huge pages; any other value is refused.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>

#include "tests/test_cli.h"

namespace hb::test {
namespace {

std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST_F(CliTest, HugePagesOnAndOffTraceTheSameHits) {
  auto [code, text] = run_cli("generate --style fur --strands 24000 --seed 2 --out " + file("fur.hair"));
  ASSERT_EQ(code, 0) << text;
  std::tie(code, text) = run_cli("rays " + file("fur.hair") + " --kind incoherent --width 64 --height 64 --out " + file("r.rays"));
  ASSERT_EQ(code, 0) << text;
  const std::string trace = " trace " + file("fur.hair") + " --variant woop-b --width 8 --leaf axis-obbs --leaf-size 16 --rays " +
                            file("r.rays") + " --stats " + file("s.json") + " --out ";
  std::tie(code, text) = run_cli("--huge-pages on" + trace + file("on.bin"));
  ASSERT_EQ(code, 0) << text;
  std::tie(code, text) = run_cli("--huge-pages off" + trace + file("off.bin"));
  ASSERT_EQ(code, 0) << text;
  EXPECT_FALSE(bytes_of(file("on.bin")).empty());
  EXPECT_EQ(bytes_of(file("on.bin")), bytes_of(file("off.bin")));
  std::tie(code, text) = run_cli("--huge-pages maybe" + trace + file("x.bin"));
  EXPECT_NE(code, 0);
  EXPECT_NE(text.find("--huge-pages"), std::string::npos) << text;
}

}  // namespace
}  // namespace hb::test

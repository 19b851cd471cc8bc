// hairbench info's model fields through the command line: the format, the
// skipped strands, curves per strand and d_max in units of the radius and of
// the bounding-box diagonal.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/test_cli.h"
#include "tests/test_files.h"

namespace hb {
namespace {

using test::CliTest;
using test::kBear;
using test::read_text;
using test::run_cli;

TEST_F(CliTest, InfoReportsFormatSkippedStrandsAndScaleFreeCurvature) {
  const std::string out = file("info.json");
  auto [code, text] = run_cli("info " + kBear + " --radius 0.05 --out " + out);
  ASSERT_EQ(code, 0) << text;
  const nlohmann::json j = nlohmann::json::parse(read_text(out));
  EXPECT_EQ(j["format"], "tfx3");
  EXPECT_EQ(j["strands_skipped"], 0);
  EXPECT_EQ(j["curves_per_strand"]["min"], 3);
  EXPECT_EQ(j["curves_per_strand"]["max"], 3);
  EXPECT_EQ(j["curves_per_strand"]["mean"], 3.0);
  EXPECT_EQ(j["radius"]["median"], 0.05f);
  const float diagonal = j["bbox_diagonal"];
  // The bear's point bounds (Python, from the file) grown by the radius.
  const float dx = 42.38490f + 42.20375f + 0.1f, dy = 114.10978f + 0.79314f + 0.1f,
              dz = 40.11622f + 159.25301f + 0.1f;
  EXPECT_NEAR(diagonal, std::sqrt(dx * dx + dy * dy + dz * dz), 1e-2f);
  for (const char* p : {"p10", "p50", "p90", "p99", "max"}) {
    const float d = j["dmax_percentiles"][p];
    EXPECT_FLOAT_EQ(float(j["dmax_percentiles_in_radius"][p]), d / 0.05f) << p;
    EXPECT_FLOAT_EQ(float(j["dmax_percentiles_in_diagonal"][p]), d / diagonal) << p;
  }
}

TEST_F(CliTest, InfoCountsTheStrandsAHairSalonFileSkips) {
  // Strands of 3, 1, 5 and 1 points: two scalp samples, then 2 and 4 curves.
  std::vector<unsigned char> b(4);
  test::patch_u32(b, 0, 4);
  for (uint32_t n : {3u, 1u, 5u, 1u}) {
    b.resize(b.size() + 4 + 12 * n);
    test::patch_u32(b, b.size() - 4 - 12 * n, n);
    for (uint32_t i = 0; i < n; ++i) test::patch_f32(b, b.size() - 12 * (n - i) + 4, 0.1f * float(i));
  }
  const std::string model = file("two.data"), out = file("info.json");
  test::write_bytes(model, b);
  auto [code, text] = run_cli("info " + model + " --radius 0.01 --out " + out);
  ASSERT_EQ(code, 0) << text;
  const nlohmann::json j = nlohmann::json::parse(read_text(out));
  EXPECT_EQ(j["format"], "hairsalon");
  EXPECT_EQ(j["strands_skipped"], 2);
  EXPECT_EQ(j["strands"], 2);
  EXPECT_EQ(j["curves"], 6);
  EXPECT_EQ(j["curves_per_strand"]["min"], 2);
  EXPECT_EQ(j["curves_per_strand"]["max"], 4);
  EXPECT_EQ(j["curves_per_strand"]["mean"], 3.0);
}

}  // namespace
}  // namespace hb

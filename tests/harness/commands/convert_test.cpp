// hairbench convert through the command line: a .hair round trip that reads
// back equal, a .pbrt with one statement per strand of one radius, refusals
// of unknown output extensions.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <tuple>

#include "core/hair/generate.h"
#include "core/hair/hair_file.h"
#include "core/hair/load.h"
#include "tests/test_cli.h"
#include "tests/test_files.h"

namespace hb {
namespace {

namespace fs = std::filesystem;
using test::CliTest;
using test::kBear;
using test::run_cli;
using test::read_text;

void expect_same_model(const HairModel& got, const HairModel& want) {
  EXPECT_EQ(got.strand_begin, want.strand_begin);
  ASSERT_EQ(got.points.size(), want.points.size());
  for (size_t i = 0; i < want.points.size(); ++i) ASSERT_EQ(got.points[i], want.points[i]) << "point " << i;
}

size_t count(const std::string& text, const std::string& part) {
  size_t n = 0;
  for (size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
  return n;
}

TEST_F(CliTest, ConvertToHairReadsBackEqual) {
  // Tapered radii, so the per-point thickness array matters.
  const HairModel m = generate_hair(HairStyle::wavy, 40, 3);
  const std::string in = file("in.hair"), out = file("out.hair");
  write_hair(in, m, kHairSegments | kHairPoints | kHairThickness);
  auto [code, text] = run_cli("convert " + in + " --out " + out);
  ASSERT_EQ(code, 0) << text;
  expect_same_model(read_hair(out), m);

  // From a format without widths: the radius option becomes every point's thickness.
  const std::string bear = file("bear.hair");
  std::tie(code, text) = run_cli("convert " + kBear + " --radius 0.125 --out " + bear);
  ASSERT_EQ(code, 0) << text;
  expect_same_model(read_hair(bear), load_model(kBear, {0.125f, 0, 1}));
}

TEST_F(CliTest, ConvertToPbrtWritesOneStatementPerStrandOfOneRadius) {
  const std::string out = file("bear.pbrt");
  auto [code, text] = run_cli("convert " + kBear + " --radius 0.05 --out " + out);
  ASSERT_EQ(code, 0) << text;
  const std::string pbrt = read_text(out);
  EXPECT_EQ(count(pbrt, "Shape \"curve\""), 48113u);
  EXPECT_EQ(count(pbrt, "\"string type\" [ \"cylinder\" ]"), 48113u);
  EXPECT_EQ(count(pbrt, "\"float width0\" [ 0.1 ] \"float width1\" [ 0.1 ]"), 48113u);
  // Strand 0 (4 points, 3 curves) starts at its first point, as the file stores it.
  EXPECT_CONTAINS(pbrt, "\"point3 P\" [ -25.912123 5.292305 -68.10365 ");
}

TEST_F(CliTest, ConvertRefusesUnknownOutputExtensions) {
  auto [code, text] = run_cli("convert " + kBear + " --radius 0.05 --out " + file("x.obj"));
  EXPECT_EQ(code, 1) << text;
  EXPECT_CONTAINS(text, file("x.obj") + ": unknown output extension \".obj\" (known: .hair, .pbrt)");
  EXPECT_FALSE(fs::exists(file("x.obj")));
  std::tie(code, text) = run_cli("convert " + kBear + " --out " + file("x.hair"));
  EXPECT_EQ(code, 1) << text;
  EXPECT_CONTAINS(text, "radius option");
}

}  // namespace
}  // namespace hb

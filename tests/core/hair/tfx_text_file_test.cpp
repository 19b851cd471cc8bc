// TressFX 2 text reading: small files written here (no such file ships), with
// commas or blanks between coordinates, and each class of malformed input
// refused with the file and the line.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "core/hair/tfx_text_file.h"
#include "tests/test_files.h"

namespace hb {
namespace {

using test::error_of;

struct TextFile : test::TempFile {
  explicit TextFile(const std::string& text) : test::TempFile(".tfx") {
    std::ofstream(path) << text;
  }
};

// Two strands in the layout the exporters wrote: header keys, then strands.
const std::string kTwoStrands =
    "version 2.0\n"
    "scale 1.0\n"
    "rotation 0 0 0\n"
    "translation 0 0 0\n"
    "bothEndsImmovable 0\n"
    "maxNumVerticesInStrand 3\n"
    "numFollowHairsPerGuideHair 4\n"
    "maxRadiusAroundGuideHair 1.5\n"
    "numStrands 2\n"
    "is sorted 1\n"
    "strand 0 numVerts 3 texcoord 0.500000 0.250000\n"
    "1.5, -2.25, 3.0\n"
    "1.5, -1.25, 3.0\n"
    "1.75, -0.25, 3.0\n"
    "\n"
    "strand 1 numVerts 2 texcoord 0.000000 000000\r\n"
    "-4 5 6e-1\r\n"
    "-4\t5.5 ,0.5\r\n";

TEST(TfxTextFile, ReadsStrandsAndPoints) {
  TextFile f(kTwoStrands);
  const HairModel m = read_tfx_text(f.str(), 0.125f);
  ASSERT_EQ(m.strand_count(), 2u);
  EXPECT_EQ(m.strand_begin, (std::vector<uint32_t>{0, 3, 5}));
  const Vec4f expected[5] = {{1.5f, -2.25f, 3.0f, 0.125f}, {1.5f, -1.25f, 3.0f, 0.125f},
                             {1.75f, -0.25f, 3.0f, 0.125f}, {-4.0f, 5.0f, 0.6f, 0.125f},
                             {-4.0f, 5.5f, 0.5f, 0.125f}};
  for (int i = 0; i < 5; ++i) EXPECT_EQ(m.points[i], expected[i]) << "point " << i;
  const Box3f b = m.bounds();
  EXPECT_EQ(b.lower, (Vec3f{-4.125f, -2.375f, 0.375f}));
  EXPECT_EQ(b.upper, (Vec3f{1.875f, 5.625f, 3.125f}));
}

TEST(TfxTextFile, RecognisesItsHeader) {
  EXPECT_TRUE(looks_like_tfx_text("version 2.0\nstrand 0"));
  EXPECT_TRUE(looks_like_tfx_text("\n  version\t2\n"));
  EXPECT_FALSE(looks_like_tfx_text("version 3.0\n"));
  EXPECT_FALSE(looks_like_tfx_text("versions 2\n"));
  EXPECT_FALSE(looks_like_tfx_text("version2\n"));
  EXPECT_FALSE(looks_like_tfx_text("HAIR"));
  EXPECT_FALSE(looks_like_tfx_text(""));
}

TEST(TfxTextFile, RejectsMalformedFilesNamingTheLine) {
  const std::string two = "version 2.0\nstrand 0 numVerts 2\n1 2 3\n2 2 3\n";  // lines 1–4
  const std::string three = "version 2.0\nstrand 0 numVerts 3\n1 2 3\n";    // a vertex short of line 4
  const std::string strand = "strand 0 numVerts 2\n1 2 3\n2 2 3\n";
  const struct {
    std::string text;
    int line;  ///< 0: the message names no line
    const char* message;
  } cases[] = {
      // empty files and other versions
      {"", 0, "empty TressFX 2 text file"},
      {"\n \n", 0, "empty TressFX 2 text file"},
      {"version 3.0\nstrand 0 numVerts 1\n1 2 3\n", 1, "unsupported TressFX text version 3.0"},
      {"\nstrand 0 numVerts 1\n1 2 3\n", 2, "expected \"version 2.x\""},
      // truncated strands, oversized and bad counts
      {two + "strand 1 numVerts 4\n1 2 3\n2 3 4\n", 5, "strand 1 announces 4 vertices but only 2 lines follow"},
      {two + "strand 1 numVerts 99999999999999\n1 2 3\n", 5, "99999999999999 vertices"},
      {two + "strand 1 numVerts 0\n", 5, "numVerts 0"},
      {two + "strand 1 numVerts -3\n", 5, "numVerts -3"},
      {two + "strand 1 numVerts many\n", 5, "expected \"strand I numVerts N"},
      {two + "strand 2 numVerts 1\n1 2 3\n", 5, "strand 2 where strand 1 was expected"},
      // vertices that are not three finite numbers
      {three + "nan, 2, 3\n1 1 1\n", 4, "vertex 1 of strand 0 is not finite"},
      {three + "1, inf, 3\n1 1 1\n", 4, "not finite"},
      {three + "1 2\n1 1 1\n", 4, "expected three numbers"},
      {three + "1 2 3 4\n1 1 1\n", 4, "expected three numbers"},
      {three + "1 2 3\n1 1 x\n", 5, "vertex 2 of strand 0"},
      // headers that disagree with the strands or ask for a transform
      {"version 2.0\nnumStrands 3\n" + strand, 2, "numStrands is 3 but the file holds 1"},
      {"version 2.0\nnumStrands -1\n" + strand, 2, "numStrands N"},
      {"version 2.0\nscale 2.0\n" + strand, 2, "not the identity"},
      {"version 2.0\nrotation 0 90 0\n" + strand, 2, "not the identity"},
      {"version 2.0\ntranslation 0 0\n" + strand, 2, "not the identity"},
  };
  for (const auto& c : cases) {
    TextFile f(c.text);
    std::string msg = error_of([&] { read_tfx_text(f.str(), 0.1f); });
    EXPECT_CONTAINS(msg, f.str());
    if (c.line > 0) {
      EXPECT_CONTAINS(msg, "line " + std::to_string(c.line) + ":");
    }
    EXPECT_CONTAINS(msg, c.message);
  }
}

TEST(TfxTextFile, RejectsBadRadius) {
  TextFile f(kTwoStrands);
  std::string msg = error_of([&] { read_tfx_text(f.str(), 0.0f); });
  EXPECT_CONTAINS(msg, f.str());
  EXPECT_CONTAINS(msg, "radius option");
}

}  // namespace
}  // namespace hb

// USC-HairSalon .data reading: files assembled here from the format
// description (the database is not shipped), one-point scalp samples skipped
// and counted, and each class of malformed input refused with the file and
// the byte offset.
#include <gtest/gtest.h>

#include <bit>
#include <limits>
#include <string>
#include <vector>

#include "core/hair/hairsalon_file.h"
#include "tests/test_files.h"

namespace hb {
namespace {

using test::error_of;
using test::patch_f32;
using test::patch_u32;
using test::write_bytes;

struct DataFile : test::TempFile {
  DataFile() : test::TempFile(".data") {}
};

void append_u32(std::vector<unsigned char>& b, uint32_t v) {
  b.resize(b.size() + 4);
  patch_u32(b, b.size() - 4, v);
}

/// strand_count, then per strand its point count and points; point j of strand
/// k is (k, j, k + j / 4).
std::vector<unsigned char> data_file(const std::vector<int>& sizes) {
  std::vector<unsigned char> b;
  append_u32(b, uint32_t(sizes.size()));
  for (size_t k = 0; k < sizes.size(); ++k) {
    append_u32(b, uint32_t(sizes[k]));
    for (int j = 0; j < sizes[k]; ++j)
      for (float c : {float(k), float(j), float(k) + float(j) / 4})
        append_u32(b, std::bit_cast<uint32_t>(c));
  }
  return b;
}

TEST(HairSalonFile, ReadsStrandsAndSkipsScalpSamples) {
  // Strands 1 and 3 are a single point and strand 4 is empty: 3 skipped.
  DataFile f;
  write_bytes(f.str(), data_file({4, 1, 3, 1, 0, 2}));
  size_t skipped = 99;
  const HairModel m = read_hairsalon(f.str(), 0.01f, &skipped);
  EXPECT_EQ(skipped, 3u);
  ASSERT_EQ(m.strand_count(), 3u);
  EXPECT_EQ(m.strand_begin, (std::vector<uint32_t>{0, 4, 7, 9}));
  EXPECT_EQ(m.points[0], (Vec4f{0, 0, 0, 0.01f}));
  EXPECT_EQ(m.points[3], (Vec4f{0, 3, 0.75f, 0.01f}));
  EXPECT_EQ(m.points[4], (Vec4f{2, 0, 2, 0.01f}));   // file strand 2
  EXPECT_EQ(m.points[8], (Vec4f{5, 1, 5.25f, 0.01f}));  // file strand 5
  const Box3f b = m.bounds();
  EXPECT_EQ(b.lower, (Vec3f{-0.01f, -0.01f, -0.01f}));
  EXPECT_FLOAT_EQ(b.upper.x, 5.01f);
  EXPECT_FLOAT_EQ(b.upper.y, 3.01f);
  EXPECT_FLOAT_EQ(b.upper.z, 5.26f);
}

/// The message of a refused file; it must name the file.
std::string refusal(const std::vector<unsigned char>& bytes) {
  DataFile f;
  write_bytes(f.str(), bytes);
  std::string msg = error_of([&] { read_hairsalon(f.str(), 0.01f); });
  EXPECT_CONTAINS(msg, f.str());
  return msg;
}

TEST(HairSalonFile, RejectsEmptyAndTruncatedFiles) {
  EXPECT_CONTAINS(refusal({}), "it has 0 bytes, the strand count at byte offset 0 needs 4");
  EXPECT_CONTAINS(refusal({1, 0}), "it has 2 bytes");
  std::vector<unsigned char> b = data_file({4, 3});  // strand 1's count at byte offset 4 + 4 + 48 = 56
  std::vector<unsigned char> cut(b.begin(), b.begin() + 58);
  EXPECT_CONTAINS(refusal(cut), "the point count of strand 1 at byte offset 56 is past the end of the file");
  cut.assign(b.begin(), b.end() - 1);
  EXPECT_CONTAINS(refusal(cut), "strand 1 (3 points × 12 bytes from byte offset 60) runs past the end of the file");
}

TEST(HairSalonFile, RejectsOversizedAndNegativeCounts) {
  std::vector<unsigned char> b = data_file({4, 3});
  patch_u32(b, 0, 0x7fffffffu);
  EXPECT_CONTAINS(refusal(b), "the strand count at byte offset 0 is 2147483647");
  patch_u32(b, 0, 0xffffffffu);
  EXPECT_CONTAINS(refusal(b), "the strand count at byte offset 0 is negative (-1)");
  b = data_file({4, 3});
  patch_u32(b, 56, 0x7fffffffu);
  EXPECT_CONTAINS(refusal(b), "strand 1 (2147483647 points");
  patch_u32(b, 56, 0xfffffffeu);
  EXPECT_CONTAINS(refusal(b), "strand 1 has a negative point count (-2) at byte offset 56");
  b = data_file({4, 3});
  patch_u32(b, 0, 1);  // one strand announced, two stored
  EXPECT_CONTAINS(refusal(b), "40 bytes follow the last strand (byte offset 56)");
}

TEST(HairSalonFile, RejectsNonFinitePoints) {
  for (float v : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    std::vector<unsigned char> b = data_file({4, 1, 3});
    const size_t at = 4 + (4 + 48) + (4 + 12) + 4 + 12 * 2;  // strand 2, point 2
    patch_f32(b, at + 4, v);
    std::string msg = refusal(b);
    EXPECT_CONTAINS(msg, "point 2 of strand 2");
    EXPECT_CONTAINS(msg, "byte offset " + std::to_string(at));
  }
}

TEST(HairSalonFile, RejectsBadRadius) {
  DataFile f;
  write_bytes(f.str(), data_file({2}));
  EXPECT_CONTAINS(error_of([&] { read_hairsalon(f.str(), -1.0f); }), "radius option");
}

}  // namespace
}  // namespace hb

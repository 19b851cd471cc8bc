// TressFX .tfx reading: v4 (the shared Ratboy asset) and v3 (the shared bear),
// files assembled from the header descriptions, and corrupt copies.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "core/error.h"
#include "tests/test_files.h"
#include "core/hair/load.h"
#include "core/hair/tfx_file.h"

#if defined(__linux__)
#include <unistd.h>
#endif

namespace hb {
namespace {

namespace fs = std::filesystem;

using test::kBear;
using test::kRatboy;

struct TempFile : test::TempFile {
  explicit TempFile(const std::string& ext = ".tfx") : test::TempFile(ext) {}
};
using test::patch_f32;
using test::patch_u32;
using test::read_bytes;
using test::error_of;
using test::write_bytes;

/// The shared asset's bytes; fails the test when the shared data is missing.
std::vector<unsigned char> ratboy_bytes() {
  std::vector<unsigned char> b = read_bytes(kRatboy);
  EXPECT_GT(b.size(), kTfxHeaderBytes) << "cannot read " << kRatboy;
  return b;
}

TEST(TfxFile, ReadsTheRatboyMohawk) {
  const HairModel m = read_tfx(kRatboy, 0.02f);
  ASSERT_EQ(m.strand_count(), 2226u);
  for (size_t k = 0; k < m.strand_count(); ++k) ASSERT_EQ(m.strand_size(k), 32u) << "strand " << k;
  EXPECT_EQ(m.curve_count(), 2226u * 31u);
  for (const Vec4f& p : m.points) ASSERT_EQ(p.w, 0.02f);
  // y is up; the mohawk spans about 21 … 111 units.
  const Box3f b = m.bounds();
  EXPECT_NEAR(b.lower.y, 21.43f, 0.1f);
  EXPECT_NEAR(b.upper.y, 110.99f, 0.1f);
  // The first vertex, as stored at byte offset 160 (the w value, inverse mass, is dropped).
  EXPECT_NEAR(m.points[0].x, 0.87354f, 1e-4f);
  EXPECT_NEAR(m.points[0].y, 81.22692f, 1e-4f);
  EXPECT_NEAR(m.points[0].z, 0.60297f, 1e-4f);
}

TEST(TfxFile, ReadsAFileBuiltFromTheHeaderDescription) {
  // 3 strands × 4 vertices, positions at byte offset 200 (not right after the header).
  std::vector<unsigned char> b(200 + 12 * 16, 0);
  patch_f32(b, 0, 4.0f);
  patch_u32(b, 4, 3);
  patch_u32(b, 8, 4);
  patch_u32(b, 12, 200);
  for (int v = 0; v < 12; ++v)
    for (int c = 0; c < 4; ++c) patch_f32(b, 200 + 16 * v + 4 * c, c == 3 ? 1.0f : float(10 * v + c));
  TempFile f;
  write_bytes(f.str(), b);
  const HairModel m = read_tfx(f.str(), 0.5f);
  ASSERT_EQ(m.strand_count(), 3u);
  ASSERT_EQ(m.points.size(), 12u);
  for (int v = 0; v < 12; ++v)
    EXPECT_EQ(m.points[v], (Vec4f{float(10 * v), float(10 * v + 1), float(10 * v + 2), 0.5f}))
        << "vertex " << v;
}

TEST(TfxFile, RejectsTruncatedCopies) {
  const std::vector<unsigned char> full = ratboy_bytes();
  for (size_t keep : {size_t(0), size_t(100), kTfxHeaderBytes, full.size() / 2,
                      kTfxHeaderBytes + 2226 * 32 * 16 - 1}) {
    std::vector<unsigned char> b(full.begin(), full.begin() + std::min(keep, full.size()));
    TempFile f;
    write_bytes(f.str(), b);
    std::string msg = error_of([&] { read_tfx(f.str(), 0.02f); });
    EXPECT_CONTAINS(msg, f.str());
    EXPECT_CONTAINS(msg, keep < kTfxHeaderBytes ? "truncated .tfx header" : "past the end of the file");
  }
}

TEST(TfxFile, RejectsOffsetBeyondTheFile) {
  std::vector<unsigned char> b = ratboy_bytes();
  patch_u32(b, 12, uint32_t(b.size() + 16));
  TempFile f;
  write_bytes(f.str(), b);
  std::string msg = error_of([&] { read_tfx(f.str(), 0.02f); });
  EXPECT_CONTAINS(msg, f.str());
  EXPECT_CONTAINS(msg, "past the end of the file");
  patch_u32(b, 12, 64);  // inside the header
  write_bytes(f.str(), b);
  EXPECT_CONTAINS(error_of([&] { read_tfx(f.str(), 0.02f); }), "inside the 160-byte header");
}

TEST(TfxFile, RejectsHugeCountsWithoutAllocating) {
  std::vector<unsigned char> b = ratboy_bytes();
  patch_u32(b, 4, 0xffffffffu);
  patch_u32(b, 8, 0xffffffffu);
  TempFile f;
  write_bytes(f.str(), b);
  EXPECT_CONTAINS(error_of([&] { read_tfx(f.str(), 0.02f); }), "past the end of the file");
}

/// Makes each coordinate of the vertex at byte offset `at` of a copy of
/// `bytes` NaN or ±inf in turn; `read` must refuse each, naming `vertex` and `at`.
template <class Read>
void expect_non_finite_refused(const std::vector<unsigned char>& bytes, size_t at, const std::string& vertex,
                               Read read) {
  const float bad[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                       -std::numeric_limits<float>::infinity()};
  for (int c = 0; c < 3; ++c) {
    std::vector<unsigned char> b = bytes;
    patch_f32(b, at + 4 * c, bad[c]);
    TempFile f;
    write_bytes(f.str(), b);
    std::string msg = error_of([&] { read(f.str()); });
    EXPECT_CONTAINS(msg, f.str());
    EXPECT_CONTAINS(msg, vertex);
    EXPECT_CONTAINS(msg, "byte offset " + std::to_string(at));
  }
}

TEST(TfxFile, RejectsNonFiniteCoordinates) {
  expect_non_finite_refused(ratboy_bytes(), kTfxHeaderBytes + 16 * (5 * 32 + 7), "vertex 7 of strand 5",
                            [](const std::string& p) { read_tfx(p, 0.02f); });
}

TEST(TfxFile, RejectsBadHeaderFields) {
  std::vector<unsigned char> b = ratboy_bytes();
  TempFile f;
  patch_f32(b, 0, 3.0f);
  write_bytes(f.str(), b);
  EXPECT_CONTAINS(error_of([&] { read_tfx(f.str(), 0.02f); }), "version");
  patch_f32(b, 0, 4.0f);
  patch_u32(b, 8, 0);
  write_bytes(f.str(), b);
  EXPECT_CONTAINS(error_of([&] { read_tfx(f.str(), 0.02f); }), "numVerticesPerStrand");
}

TEST(TfxFile, RejectsBadRadius) {
  const float bad[] = {0.0f, -0.01f, std::numeric_limits<float>::quiet_NaN(),
                       std::numeric_limits<float>::infinity()};
  for (float r : bad) {
    std::string msg = error_of([&] { read_tfx(kRatboy, r); });
    EXPECT_CONTAINS(msg, "radius option");
    EXPECT_CONTAINS(msg, kRatboy);
  }
}

// Version 3. The expected numbers were computed from the file with Python's
// struct module (version, counts and offset from the header words, positions
// as '<3f' from byte offset 296), not with this reader.

constexpr uint32_t kBearStrands = 48113;
constexpr size_t kBearPositions = 296;  // the header's verticesOffset

std::vector<unsigned char> bear_bytes() {
  std::vector<unsigned char> b = read_bytes(kBear);
  EXPECT_EQ(b.size(), kTfx3HeaderBytes + kBearStrands * 4 * 12) << "cannot read " << kBear;
  return b;
}

TEST(Tfx3File, ReadsTheBear) {
  const HairModel m = read_tfx3(kBear, 0.1f);
  ASSERT_EQ(m.strand_count(), kBearStrands);
  for (size_t k = 0; k < m.strand_count(); ++k) ASSERT_EQ(m.strand_size(k), 4u) << "strand " << k;
  EXPECT_EQ(m.curve_count(), 3u * kBearStrands);
  for (const Vec4f& p : m.points) ASSERT_EQ(p.w, 0.1f);
  // The points' bounds, grown by the radius; y is up, the body lies along z.
  const Box3f b = m.bounds();
  EXPECT_NEAR(b.lower.x, -42.20375f - 0.1f, 1e-3f);
  EXPECT_NEAR(b.lower.y, -0.79314f - 0.1f, 1e-3f);
  EXPECT_NEAR(b.lower.z, -159.25301f - 0.1f, 1e-3f);
  EXPECT_NEAR(b.upper.x, 42.38490f + 0.1f, 1e-3f);
  EXPECT_NEAR(b.upper.y, 114.10978f + 0.1f, 1e-3f);
  EXPECT_NEAR(b.upper.z, 40.11622f + 0.1f, 1e-3f);
  EXPECT_EQ(m.points[0].xyz(), (Vec3f{-25.91212272644043f, 5.292304992675781f, -68.10365295410156f}));
  EXPECT_EQ(m.points[3].xyz(), (Vec3f{-24.201169967651367f, 3.0668063163757324f, -67.96601104736328f}));
  EXPECT_EQ(m.points[1000 * 4 + 2].xyz(), (Vec3f{37.46565246582031f, 61.1136589050293f, -58.90517044067383f}));
  EXPECT_EQ(m.points.back().xyz(), (Vec3f{34.456790924072266f, 56.361358642578125f, -11.171076774597168f}));
}

TEST(Tfx3File, ReadsAFileBuiltFromTheHeaderDescription) {
  // 2 strands × 3 vertices, positions at byte offset 400; the other offsets
  // point at data the reader does not need.
  std::vector<unsigned char> b(400 + 6 * 12, 0);
  patch_f32(b, 0, 3.1f);
  patch_u32(b, 4, 2);
  patch_u32(b, 8, 3);
  patch_u32(b, 12, 4);  // numFollowHairsPerGuideHair, ignored
  b[16] = 1;            // bothEndsImmovable, ignored
  patch_u32(b, 144, 400);
  patch_u32(b, 148, 300);
  for (int v = 0; v < 6; ++v)
    for (int c = 0; c < 3; ++c) patch_f32(b, 400 + 12 * v + 4 * c, float(10 * v + c) - 0.5f);
  TempFile f(".bin");
  write_bytes(f.str(), b);
  const HairModel m = read_tfx3(f.str(), 0.25f);
  ASSERT_EQ(m.strand_count(), 2u);
  EXPECT_EQ(m.strand_begin, (std::vector<uint32_t>{0, 3, 6}));
  for (int v = 0; v < 6; ++v)
    EXPECT_EQ(m.points[v], (Vec4f{float(10 * v) - 0.5f, float(10 * v + 1) - 0.5f, float(10 * v + 2) - 0.5f, 0.25f}))
        << "vertex " << v;
}

TEST(Tfx3File, RejectsTruncatedAndEmptyCopies) {
  const std::vector<unsigned char> full = bear_bytes();
  for (size_t keep : {size_t(0), size_t(150), kTfx3HeaderBytes, full.size() / 2, full.size() - 1}) {
    std::vector<unsigned char> b(full.begin(), full.begin() + std::min(keep, full.size()));
    TempFile f;
    write_bytes(f.str(), b);
    std::string msg = error_of([&] { read_tfx3(f.str(), 0.1f); });
    EXPECT_CONTAINS(msg, f.str());
    if (keep < kTfx3HeaderBytes) {
      EXPECT_CONTAINS(msg, "truncated .tfx header: the file has " + std::to_string(keep) + " bytes");
    } else {
      EXPECT_CONTAINS(msg, "past the end of the file (" + std::to_string(keep) + " bytes)");
      EXPECT_CONTAINS(msg, "from byte offset 296");
    }
  }
}

TEST(Tfx3File, RejectsHugeCountsAndBadOffsets) {
  std::vector<unsigned char> b = bear_bytes();
  TempFile f;
  patch_u32(b, 4, 0xffffffffu);
  patch_u32(b, 8, 0xffffffffu);
  write_bytes(f.str(), b);
  EXPECT_CONTAINS(error_of([&] { read_tfx3(f.str(), 0.1f); }), "past the end of the file");
  b = bear_bytes();
  patch_u32(b, 4, kBearStrands + 1);  // one strand more than the file holds
  write_bytes(f.str(), b);
  EXPECT_CONTAINS(error_of([&] { read_tfx3(f.str(), 0.1f); }), "48114 strands × 4 vertices × 12 bytes");
  b = bear_bytes();
  patch_u32(b, 144, 200);
  write_bytes(f.str(), b);
  EXPECT_CONTAINS(error_of([&] { read_tfx3(f.str(), 0.1f); }),
                  "verticesOffset (byte offset 144) is 200, inside the 296-byte header");
  patch_u32(b, 144, uint32_t(b.size() + 12));
  write_bytes(f.str(), b);
  EXPECT_CONTAINS(error_of([&] { read_tfx3(f.str(), 0.1f); }), "past the end of the file");
  b = bear_bytes();
  patch_u32(b, 8, 0);
  write_bytes(f.str(), b);
  EXPECT_CONTAINS(error_of([&] { read_tfx3(f.str(), 0.1f); }), "numVerticesPerStrand (byte offset 8) is 0");
}

TEST(Tfx3File, RejectsNonFiniteCoordinates) {
  expect_non_finite_refused(bear_bytes(), kBearPositions + 12 * (5 * 4 + 2), "vertex 2 of strand 5",
                            [](const std::string& p) { read_tfx3(p, 0.1f); });
}

TEST(Tfx3File, EachVersionReaderRefusesTheOther) {
  std::string msg = error_of([&] { read_tfx3(kRatboy, 0.1f); });
  EXPECT_CONTAINS(msg, kRatboy);
  EXPECT_CONTAINS(msg, "unsupported .tfx version 4.000000 at byte offset 0 (this reader knows version 3)");
  msg = error_of([&] { read_tfx(kBear, 0.1f); });
  EXPECT_CONTAINS(msg, kBear);
  EXPECT_CONTAINS(msg, "unsupported .tfx version 3.000000 at byte offset 0 (this reader knows version 4)");
  EXPECT_CONTAINS(error_of([&] { read_tfx3(kBear, 0.0f); }), "radius option");
}

TEST(LoadModel, ReadsTfxWithRadiusAndDensify) {
  LoadOptions o;
  EXPECT_CONTAINS(error_of([&] { load_model(kRatboy, o); }), "radius option");  // .tfx needs one
  o.radius = 0.03f;
  EXPECT_EQ(load_model(kRatboy, o).strand_count(), 2226u);
  o.densify = 2;
  const HairModel d = load_model(kRatboy, o);
  EXPECT_EQ(d.strand_count(), 3u * 2226u);
  EXPECT_EQ(d.points.size(), 3u * 2226u * 32u);
}

}  // namespace
}  // namespace hb

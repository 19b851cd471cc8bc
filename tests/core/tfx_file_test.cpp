// TressFX .tfx v4 reading: the shared Ratboy asset, a file assembled from the
// header description, and corrupt copies.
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

#ifndef HB_SHARED_DIR
#define HB_SHARED_DIR "/work/shared"
#endif

namespace hb {
namespace {

namespace fs = std::filesystem;

const std::string kRatboy = HB_SHARED_DIR "/data/tressfx-ratboy/Ratboy_mohawk.tfx";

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

TEST(TfxFile, RejectsNonFiniteCoordinates) {
  for (float v : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    std::vector<unsigned char> b = ratboy_bytes();
    const size_t at = kTfxHeaderBytes + 16 * (5 * 32 + 7);  // strand 5, vertex 7
    patch_f32(b, at + 4, v);
    TempFile f;
    write_bytes(f.str(), b);
    std::string msg = error_of([&] { read_tfx(f.str(), 0.02f); });
    EXPECT_CONTAINS(msg, f.str());
    EXPECT_CONTAINS(msg, "vertex 7 of strand 5");
    EXPECT_CONTAINS(msg, "byte offset " + std::to_string(at));
  }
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

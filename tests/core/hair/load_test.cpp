// load_model's dispatch by content: each format found whatever the file is
// called (.data excepted, which has no signature), the report of skipped
// strands, and clear refusals of empty and unknown files.
#include <gtest/gtest.h>

#include <bit>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/hair/hair_file.h"
#include "core/hair/load.h"
#include "tests/test_files.h"

namespace hb {
namespace {

using test::error_of;
using test::read_bytes;
using test::write_bytes;

using test::kBear;
using test::kRatboy;

/// A copy of `bytes` under a name that says nothing of its format.
struct Copy : test::TempFile {
  Copy(const std::vector<unsigned char>& bytes, const std::string& ext = ".model") : test::TempFile(ext) {
    write_bytes(str(), bytes);
  }
};

std::vector<unsigned char> text_bytes(const std::string& s) { return {s.begin(), s.end()}; }

TEST(LoadModel, FindsEachFormatByContent) {
  HairModel two;
  const Vec4f pts[3] = {{0, 0, 0, 0.5f}, {1, 0, 0, 0.5f}, {2, 1, 0, 0.25f}};
  two.add_strand(pts, 3);
  two.add_strand(pts, 2);
  test::TempFile hair(".hair");
  write_hair(hair.str(), two);

  const struct {
    std::vector<unsigned char> bytes;
    ModelFormat format;
    size_t strands;
  } cases[] = {
      {read_bytes(hair.str()), ModelFormat::hair, 2},
      {read_bytes(kRatboy), ModelFormat::tfx4, 2226},
      {read_bytes(kBear), ModelFormat::tfx3, 48113},
      {text_bytes("version 2.0\nstrand 0 numVerts 2\n0 0 0\n1 1 1\n"), ModelFormat::tfx_text, 1},
  };
  for (const auto& c : cases) {
    for (const char* ext : {".model", ".tfx", ".hair", ".data"}) {
      Copy f(c.bytes, ext);
      EXPECT_EQ(detect_model_format(f.str()), c.format) << model_format_name(c.format) << " named " << ext;
      LoadOptions o;
      o.radius = 0.1f;
      LoadReport r;
      r.strands_skipped = 7;
      EXPECT_EQ(load_model(f.str(), o, &r).strand_count(), c.strands) << model_format_name(c.format);
      EXPECT_EQ(r.format, c.format);
      EXPECT_EQ(r.strands_skipped, 0u);
    }
  }
}

TEST(LoadModel, ReadsHairSalonByExtensionAndReportsSkippedStrands) {
  // 3 strands: 2 points, 1 point (a scalp sample), 2 points.
  std::vector<unsigned char> b;
  auto u32 = [&](uint32_t v) {
    b.resize(b.size() + 4);
    test::patch_u32(b, b.size() - 4, v);
  };
  u32(3);
  for (uint32_t n : {2u, 1u, 2u}) {
    u32(n);
    for (uint32_t i = 0; i < 3 * n; ++i) u32(std::bit_cast<uint32_t>(float(i)));
  }
  Copy f(b, ".DATA");
  EXPECT_EQ(detect_model_format(f.str()), ModelFormat::hairsalon);
  LoadOptions o;
  EXPECT_CONTAINS(error_of([&] { load_model(f.str(), o); }), "radius option");
  o.radius = 0.02f;
  LoadReport r;
  const HairModel m = load_model(f.str(), o, &r);
  EXPECT_EQ(r.format, ModelFormat::hairsalon);
  EXPECT_EQ(r.strands_skipped, 1u);
  EXPECT_EQ(m.strand_count(), 2u);
  EXPECT_EQ(m.curve_count(), 2u);
  // The same bytes under another name are no known format.
  Copy other(b, ".bin");
  EXPECT_CONTAINS(error_of([&] { load_model(other.str(), o); }), "unknown model format");
}

TEST(LoadModel, RejectsEmptyAndUnknownFiles) {
  for (const char* ext : {".hair", ".tfx", ".data", ".obj"}) {
    Copy empty({}, ext);
    std::string msg = error_of([&] { load_model(empty.str(), {}); });
    EXPECT_CONTAINS(msg, empty.str());
    EXPECT_CONTAINS(msg, "empty file (0 bytes)");
  }
  // A binary .tfx of version 6 and a TressFX 3 project text are no known format.
  std::vector<unsigned char> v6 = read_bytes(kRatboy);
  test::patch_f32(v6, 0, 6.0f);
  Copy six(v6, ".tfx");
  std::string msg = error_of([&] { load_model(six.str(), {0.1f, 0, 1}); });
  EXPECT_CONTAINS(msg, six.str());
  EXPECT_CONTAINS(msg, "unknown model format (the bytes at byte offset 0 are 00 00 c0 40 ");
  for (const char* known : {".hair", "TressFX 4 or 3", "TressFX 2 text", "USC-HairSalon .data"})
    EXPECT_CONTAINS(msg, known);
  Copy project(text_bytes("version 3.0\nbear.tfx 4 1.2\n"), ".tfxproj");
  EXPECT_CONTAINS(error_of([&] { load_model(project.str(), {0.1f, 0, 1}); }), "unknown model format");
  // A missing file and a folder.
  test::TempFile missing(".hair");
  EXPECT_CONTAINS(error_of([&] { load_model(missing.str(), {}); }), "cannot open model file");
  EXPECT_CONTAINS(error_of([&] { load_model(std::filesystem::temp_directory_path().string(), {}); }),
                  "is a directory");
}

TEST(LoadModel, DispatchedReadersKeepTheirMessages) {
  // A truncated bear still says where its positions run out.
  std::vector<unsigned char> b = read_bytes(kBear);
  b.resize(1000);
  Copy f(b);
  std::string msg = error_of([&] { load_model(f.str(), {0.1f, 0, 1}); });
  EXPECT_CONTAINS(msg, f.str());
  EXPECT_CONTAINS(msg, "from byte offset 296) run past the end of the file (1000 bytes)");
}

}  // namespace
}  // namespace hb

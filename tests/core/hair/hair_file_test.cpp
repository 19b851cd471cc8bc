// .hair reading and writing: round trips for every array combination, a file
// assembled byte by byte from the format description, every class of corrupt
// input, and load_model's dispatch and options.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "core/error.h"
#include "tests/test_files.h"
#include "core/hair/hair_file.h"
#include "core/hair/load.h"
#include "core/math/random.h"

#if defined(__linux__)
#include <sys/resource.h>
#include <unistd.h>
#endif

namespace hb {
namespace {

namespace fs = std::filesystem;

struct TempFile : test::TempFile {
  explicit TempFile(const std::string& ext = ".hair") : test::TempFile(ext) {}
};
using test::patch_f32;
using test::patch_u32;
using test::read_bytes;
using test::error_of;
using test::write_bytes;
void append_u32(std::vector<unsigned char>& b, uint32_t v) {
  b.resize(b.size() + 4);
  patch_u32(b, b.size() - 4, v);
}
void append_f32(std::vector<unsigned char>& b, float v) { append_u32(b, std::bit_cast<uint32_t>(v)); }

/// A random model the given arrays can represent: equal strand sizes without
/// segments, one radius without thickness. Strands of a single point occur.
HairModel random_model(uint64_t seed, uint32_t arrays) {
  Rng rng(seed);
  const unsigned strands = 1 + rng.below(12);
  const unsigned common_size = 1 + rng.below(8);
  const float common_radius = rng.uniform(0.01f, 0.2f);
  HairModel m;
  std::vector<Vec4f> pts;
  for (unsigned k = 0; k < strands; ++k) {
    pts.resize((arrays & kHairSegments) ? 1 + rng.below(10) : common_size);
    for (Vec4f& p : pts)
      p = Vec4f(rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(-50, 50),
                (arrays & kHairThickness) ? rng.uniform(0.001f, 0.5f) : common_radius);
    m.add_strand(pts.data(), pts.size());
  }
  return m;
}

TEST(HairFile, RoundTripsEveryArrayCombination) {
  // The 16 combinations of the optional arrays with points (flag 2) always set.
  for (uint32_t optional = 0; optional < 16; ++optional) {
    const uint32_t arrays = kHairPoints | (optional & 1 ? kHairSegments : 0) |
                            (optional & 2 ? kHairThickness : 0) |
                            (optional & 4 ? kHairTransparency : 0) | (optional & 8 ? kHairColors : 0);
    for (uint64_t seed = 1; seed <= 8; ++seed) {
      const HairModel m = random_model(seed * 100 + arrays, arrays);
      TempFile f;
      write_hair(f.str(), m, arrays);
      // The size says the arrays are the ones asked for, in their widths.
      uint64_t expected = kHairHeaderBytes + 12 * m.points.size();
      if (arrays & kHairSegments) expected += 2 * m.strand_count();
      if (arrays & kHairThickness) expected += 4 * m.points.size();
      if (arrays & kHairTransparency) expected += 4 * m.points.size();
      if (arrays & kHairColors) expected += 12 * m.points.size();
      EXPECT_EQ(fs::file_size(f.path), expected) << "arrays " << arrays << " seed " << seed;
      const HairModel r = read_hair(f.str());
      EXPECT_EQ(r.strand_begin, m.strand_begin) << "arrays " << arrays << " seed " << seed;
      ASSERT_EQ(r.points.size(), m.points.size()) << "arrays " << arrays << " seed " << seed;
      for (size_t i = 0; i < m.points.size(); ++i)
        EXPECT_EQ(r.points[i], m.points[i])
            << "arrays " << arrays << " seed " << seed << " point " << i << ": wrote ("
                                            << m.points[i].x << ", " << m.points[i].y << ", " << m.points[i].z
                                            << ", r " << m.points[i].w << ")";
    }
  }
}

TEST(HairFile, ReadsAFileBuiltFromTheFormatDescription) {
  // Two hairs of 1 and 2 segments, thickness array, written without the writer.
  std::vector<unsigned char> b = {'H', 'A', 'I', 'R'};
  append_u32(b, 2);                                       // hair_count
  append_u32(b, 5);                                       // point_count
  append_u32(b, kHairSegments | kHairPoints | kHairThickness | kHairColors);
  append_u32(b, 7);                                       // default_segments (unused)
  append_f32(b, 9.0f);                                    // default_thickness (unused)
  append_f32(b, 0.0f);                                    // default_transparency
  for (int i = 0; i < 3; ++i) append_f32(b, 1.0f);        // default_color
  b.resize(kHairHeaderBytes, 0);                          // info
  b.insert(b.end(), {1, 0, 2, 0});                        // segments 1, 2
  for (int i = 0; i < 15; ++i) append_f32(b, float(i));   // points
  for (int i = 0; i < 5; ++i) append_f32(b, 0.1f * float(i + 1));  // thickness (diameters)
  for (int i = 0; i < 15; ++i) append_f32(b, 0.25f);      // colors, skipped
  TempFile f;
  write_bytes(f.str(), b);
  const HairModel m = read_hair(f.str());
  ASSERT_EQ(m.strand_count(), 2u);
  EXPECT_EQ(m.strand_size(0), 2u);
  EXPECT_EQ(m.strand_size(1), 3u);
  ASSERT_EQ(m.points.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(m.points[i].xyz(), (Vec3f{float(3 * i), float(3 * i + 1), float(3 * i + 2)})) << "point " << i;
    EXPECT_FLOAT_EQ(m.points[i].w, 0.05f * float(i + 1)) << "point " << i << ": radius is half the thickness";
  }
}

TEST(HairFile, DefaultsApplyWithoutSegmentsAndThickness) {
  std::vector<unsigned char> b = {'H', 'A', 'I', 'R'};
  append_u32(b, 3);      // hair_count
  append_u32(b, 9);      // point_count = 3 × (2 + 1)
  append_u32(b, kHairPoints);
  append_u32(b, 2);      // default_segments
  append_f32(b, 0.5f);   // default_thickness
  b.resize(kHairHeaderBytes, 0);
  for (int i = 0; i < 27; ++i) append_f32(b, float(i));
  b.insert(b.end(), {'p', 'a', 'd'});  // trailing bytes are accepted
  TempFile f;
  write_bytes(f.str(), b);
  const HairModel m = read_hair(f.str());
  ASSERT_EQ(m.strand_count(), 3u);
  for (size_t k = 0; k < 3; ++k) EXPECT_EQ(m.strand_size(k), 3u) << "strand " << k;
  for (const Vec4f& p : m.points) EXPECT_EQ(p.w, 0.25f);
}

TEST(HairFile, WriterRefusesWhatTheArraysCannotHold) {
  HairModel uneven;
  Vec4f pts[3] = {{0, 0, 0, 0.1f}, {1, 0, 0, 0.1f}, {2, 0, 0, 0.2f}};
  uneven.add_strand(pts, 2);
  uneven.add_strand(pts, 3);
  TempFile f;
  EXPECT_CONTAINS(error_of([&] { write_hair(f.str(), uneven, kHairPoints | kHairThickness); }), "same size");
  EXPECT_CONTAINS(error_of([&] { write_hair(f.str(), uneven, kHairPoints | kHairSegments); }),
                  "radii must be equal");
  EXPECT_CONTAINS(error_of([&] { write_hair(f.str(), uneven, kHairSegments | kHairThickness); }),
                  "points array");
  EXPECT_CONTAINS(error_of([&] { write_hair(f.str(), uneven, kHairPoints | 32); }), "unknown array flags");
  HairModel long_strand;
  std::vector<Vec4f> many(65537, Vec4f(0, 0, 0, 0.1f));
  long_strand.add_strand(many.data(), many.size());
  EXPECT_CONTAINS(error_of([&] { write_hair(f.str(), long_strand); }), "65535");
  HairModel bad_radius;
  Vec4f neg[2] = {{0, 0, 0, -0.1f}, {1, 0, 0, -0.1f}};
  bad_radius.add_strand(neg, 2);
  EXPECT_CONTAINS(error_of([&] { write_hair(f.str(), bad_radius); }), "positive");
  // Each of these names the file.
  EXPECT_CONTAINS(error_of([&] { write_hair(f.str(), uneven, kHairPoints); }), f.str());
}

/// A valid file to corrupt: 4 strands of 3 points, segments, points and thickness.
struct CorruptFixture {
  TempFile file;
  HairModel model;
  std::vector<unsigned char> bytes;
  static constexpr size_t kPoints = kHairHeaderBytes + 2 * 4;  // byte offset of the points
  static constexpr size_t kThickness = kPoints + 12 * 12;
  CorruptFixture() {
    Vec4f pts[3] = {{0, 0, 0, 0.1f}, {0, 1, 0, 0.1f}, {0, 2, 0, 0.05f}};
    for (int k = 0; k < 4; ++k) model.add_strand(pts, 3);
    write_hair(file.str(), model);
    bytes = read_bytes(file.str());
  }
  std::string read_error() {
    write_bytes(file.str(), bytes);
    std::string msg = error_of([&] { read_hair(file.str()); });
    EXPECT_CONTAINS(msg, file.str());  // every message names the file
    return msg;
  }
};

TEST(HairFile, RejectsMissingFile) {
  TempFile f;
  std::string msg = error_of([&] { read_hair(f.str()); });
  EXPECT_CONTAINS(msg, f.str());
  EXPECT_CONTAINS(msg, "cannot open");
}

TEST(HairFile, RejectsWrongMagic) {
  CorruptFixture c;
  c.bytes[3] = 'X';
  EXPECT_CONTAINS(c.read_error(), "magic");
}

TEST(HairFile, RejectsTruncatedHeader) {
  CorruptFixture c;
  c.bytes.resize(100);
  EXPECT_CONTAINS(c.read_error(), "truncated .hair header");
  c.bytes.clear();
  EXPECT_CONTAINS(c.read_error(), "0 bytes");
}

TEST(HairFile, RejectsMissingPointsArray) {
  CorruptFixture c;
  patch_u32(c.bytes, 12, kHairSegments | kHairThickness);
  EXPECT_CONTAINS(c.read_error(), "no points array");
}

TEST(HairFile, RejectsArraysLargerThanTheFile) {
  {
    CorruptFixture c;  // thickness cut short
    c.bytes.resize(c.bytes.size() - 2);
    std::string msg = c.read_error();
    EXPECT_CONTAINS(msg, "thickness array");
    EXPECT_CONTAINS(msg, "byte offset " + std::to_string(CorruptFixture::kThickness));
  }
  {
    CorruptFixture c;  // points cut short
    c.bytes.resize(CorruptFixture::kPoints + 20);
    EXPECT_CONTAINS(c.read_error(), "points array");
  }
  {
    CorruptFixture c;  // transparency announced but absent
    patch_u32(c.bytes, 12, kHairSegments | kHairPoints | kHairThickness | kHairTransparency);
    EXPECT_CONTAINS(c.read_error(), "transparency array");
  }
  {
    CorruptFixture c;  // a hair count whose segments array cannot fit
    patch_u32(c.bytes, 4, 0xfffffff0u);
    EXPECT_CONTAINS(c.read_error(), "segments array");
  }
}

#if defined(__linux__) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
/// Caps the address space at its current size plus `extra` bytes while alive,
/// so an allocation sized from a header word fails instead of succeeding lazily.
struct AddressSpaceCap {
  rlimit old{};
  bool active = false;
  explicit AddressSpaceCap(size_t extra) {
    std::ifstream statm("/proc/self/statm");
    size_t pages = 0;
    if (!(statm >> pages) || getrlimit(RLIMIT_AS, &old) != 0) return;
    rlimit cap = old;
    const rlim_t want = rlim_t(pages) * rlim_t(sysconf(_SC_PAGESIZE)) + extra;
    if (old.rlim_cur != RLIM_INFINITY && old.rlim_cur <= want) return;
    cap.rlim_cur = want;
    active = setrlimit(RLIMIT_AS, &cap) == 0;
  }
  ~AddressSpaceCap() {
    if (active) setrlimit(RLIMIT_AS, &old);
  }
};
#else
struct AddressSpaceCap {  // sanitizers reserve huge shadow regions; no cap there
  explicit AddressSpaceCap(size_t) {}
};
#endif

TEST(HairFile, HugePointCountFailsWithoutAllocating) {
  // Header claims 2^32 − 16 points (64 GiB as Vec4f) but the file is tiny; the
  // reader must say so from the file length. Under the address-space cap an
  // allocation from the header would throw std::bad_alloc, not hb::Error.
  for (uint32_t arrays : {kHairPoints, kHairPoints | kHairSegments}) {
    CorruptFixture c;
    patch_u32(c.bytes, 8, 0xfffffff0u);
    patch_u32(c.bytes, 12, arrays);
    write_bytes(c.file.str(), c.bytes);
    std::string msg;
    {
      AddressSpaceCap cap(size_t(1) << 30);
      msg = error_of([&] { read_hair(c.file.str()); });
    }
    EXPECT_CONTAINS(msg, c.file.str());
    EXPECT_CONTAINS(msg, "points array");
  }
}

TEST(HairFile, RejectsSegmentsThatDoNotAddUpToPointCount) {
  CorruptFixture c;
  c.bytes[kHairHeaderBytes + 2 * 1] = 3;  // strand 1: 3 segments instead of 2
  std::string msg = c.read_error();
  EXPECT_CONTAINS(msg, "13 points");
  EXPECT_CONTAINS(msg, "point_count");

  CorruptFixture d;  // no segments array: 4 × (default 2 + 1) ≠ 12 once default is 3
  std::vector<unsigned char> b(d.bytes.begin(), d.bytes.begin() + kHairHeaderBytes);
  b.insert(b.end(), d.bytes.begin() + CorruptFixture::kPoints, d.bytes.end());
  d.bytes = b;
  patch_u32(d.bytes, 12, kHairPoints | kHairThickness);
  patch_u32(d.bytes, 16, 3);
  EXPECT_CONTAINS(d.read_error(), "default_segments 3");
  patch_u32(d.bytes, 16, 2);  // and the corrected file reads
  write_bytes(d.file.str(), d.bytes);
  EXPECT_EQ(read_hair(d.file.str()).strand_begin, d.model.strand_begin);
}

TEST(HairFile, RejectsNonFiniteCoordinates) {
  const float bad[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                       -std::numeric_limits<float>::infinity()};
  for (float v : bad) {
    CorruptFixture c;
    // Point 7 is the second point of strand 2; corrupt its z.
    const size_t at = CorruptFixture::kPoints + 12 * 7;
    patch_f32(c.bytes, at + 8, v);
    std::string msg = c.read_error();
    EXPECT_CONTAINS(msg, "point 7");
    EXPECT_CONTAINS(msg, "strand 2");
    EXPECT_CONTAINS(msg, "byte offset " + std::to_string(at));
  }
}

TEST(HairFile, RejectsBadThickness) {
  const float bad[] = {-0.1f, 0.0f, std::numeric_limits<float>::quiet_NaN(),
                       std::numeric_limits<float>::infinity()};
  for (float v : bad) {
    CorruptFixture c;
    patch_f32(c.bytes, CorruptFixture::kThickness + 4 * 10, v);  // point 10, strand 3
    std::string msg = c.read_error();
    EXPECT_CONTAINS(msg, "thickness");
    EXPECT_CONTAINS(msg, "strand 3");
  }
  // Without a thickness array the default must be valid.
  CorruptFixture d;
  d.bytes.resize(CorruptFixture::kThickness);
  patch_u32(d.bytes, 12, kHairSegments | kHairPoints);
  patch_f32(d.bytes, 20, -1.0f);
  EXPECT_CONTAINS(d.read_error(), "default_thickness");
}

TEST(HairFile, AcceptsTrailingBytes) {
  CorruptFixture c;
  c.bytes.insert(c.bytes.end(), 37, 0xab);
  write_bytes(c.file.str(), c.bytes);
  const HairModel m = read_hair(c.file.str());
  EXPECT_EQ(m.strand_begin, c.model.strand_begin);
  EXPECT_EQ(m.points.size(), c.model.points.size());
}

// load_model: dispatch, options, validation.

TEST(LoadModel, ReadsHairAndOverridesRadius) {
  HairModel m = random_model(5, kHairPoints | kHairSegments | kHairThickness);
  TempFile f;
  write_hair(f.str(), m);
  HairModel as_is = load_model(f.str(), {});
  EXPECT_EQ(as_is.points.size(), m.points.size());
  for (size_t i = 0; i < m.points.size(); ++i) EXPECT_EQ(as_is.points[i], m.points[i]) << "point " << i;
  LoadOptions o;
  o.radius = 0.75f;
  for (const Vec4f& p : load_model(f.str(), o).points) EXPECT_EQ(p.w, 0.75f);
}

TEST(LoadModel, ExtensionIsCaseInsensitive) {
  HairModel m = random_model(6, kHairPoints | kHairSegments | kHairThickness);
  TempFile f(".HAIR");
  write_hair(f.str(), m);
  EXPECT_EQ(load_model(f.str(), {}).strand_begin, m.strand_begin);
}

TEST(LoadModel, RejectsUnknownContent) {
  TempFile f(".obj");
  write_bytes(f.str(), {'o', ' ', 'c', 'u', 'b', 'e', '\n'});
  std::string msg = error_of([&] { load_model(f.str(), {}); });
  EXPECT_CONTAINS(msg, f.str());
  EXPECT_CONTAINS(msg, ".hair");
  EXPECT_CONTAINS(msg, ".tfx");
}

TEST(LoadModel, RejectsBadRadiusOption) {
  TempFile f;
  write_hair(f.str(), random_model(7, kHairPoints | kHairSegments | kHairThickness));
  for (float r : {-1.0f, std::numeric_limits<float>::quiet_NaN()}) {
    LoadOptions o;
    o.radius = r;
    EXPECT_CONTAINS(error_of([&] { load_model(f.str(), o); }), "radius option");
  }
}

TEST(LoadModel, RejectsModelWithoutCurves) {
  HairModel m;
  Vec4f p{0, 0, 0, 0.1f};
  for (int k = 0; k < 3; ++k) m.add_strand(&p, 1);  // single points make no curves
  TempFile f;
  write_hair(f.str(), m);
  EXPECT_EQ(read_hair(f.str()).strand_count(), 3u);  // the reader accepts them
  std::string msg = error_of([&] { load_model(f.str(), {}); });
  EXPECT_CONTAINS(msg, "empty model");
  EXPECT_CONTAINS(msg, f.str());
}

TEST(LoadModel, DensifiesOnRequest) {
  HairModel m = random_model(8, kHairPoints | kHairSegments | kHairThickness);
  TempFile f;
  write_hair(f.str(), m);
  LoadOptions o;
  o.densify = 3;
  o.seed = 11;
  HairModel d = load_model(f.str(), o);
  EXPECT_EQ(d.strand_count(), 4 * m.strand_count());
  EXPECT_EQ(d.points.size(), 4 * m.points.size());
  HairModel again = load_model(f.str(), o);
  EXPECT_EQ(again.points.size(), d.points.size());
  EXPECT_TRUE(std::equal(d.points.begin(), d.points.end(), again.points.begin()))
      << "densify is deterministic";
}

}  // namespace
}  // namespace hb

// pbrt-v4 curve output: the statements parse back to the suite's own Bézier
// control points and widths, one statement per strand of one radius and one
// per curve otherwise.
#include <gtest/gtest.h>

#include <charconv>
#include <sstream>
#include <string>
#include <vector>

#include "core/hair/pbrt_file.h"
#include "tests/test_files.h"

namespace hb {
namespace {

/// What one Shape statement says.
struct Statement {
  std::string text;
  std::vector<float> p, width0, width1;
};

/// The floats between the "[" after `name` and the next "]".
std::vector<float> floats_after(const std::string& s, const std::string& name) {
  std::vector<float> v;
  size_t at = s.find(name);
  if (at == std::string::npos) return v;
  at = s.find('[', at) + 1;
  const size_t end = s.find(']', at);
  std::istringstream in(s.substr(at, end - at));
  std::string word;
  while (in >> word) {
    float f = 0;
    auto [ptr, ec] = std::from_chars(word.data(), word.data() + word.size(), f);
    EXPECT_TRUE(ec == std::errc() && ptr == word.data() + word.size()) << "not a number: " << word;
    v.push_back(f);
  }
  return v;
}

std::vector<Statement> statements_of(const std::string& path) {
  const std::string s = test::read_text(path);
  std::vector<Statement> out;
  for (size_t at = s.find("Shape"); at != std::string::npos;) {
    const size_t next = s.find("Shape", at + 1);
    Statement st;
    st.text = s.substr(at, next == std::string::npos ? std::string::npos : next - at);
    st.p = floats_after(st.text, "\"point3 P\"");
    st.width0 = floats_after(st.text, "\"float width0\"");
    st.width1 = floats_after(st.text, "\"float width1\"");
    out.push_back(st);
    at = next;
  }
  return out;
}

TEST(PbrtFile, WritesTheTracedBeziersAndWidths) {
  HairModel m;
  const Vec4f even[3] = {{0, 0, 0, 0.5f}, {1, 0.25f, 0, 0.5f}, {2, 1, 0.1f, 0.5f}};
  const Vec4f tapered[3] = {{5, 0, 0, 0.3f}, {5, 1, 0, 0.2f}, {5.5f, 2, 0.3f, 0.1f}};
  const Vec4f single = {9, 9, 9, 0.4f};
  m.add_strand(even, 3);
  m.add_strand(&single, 1);  // no curve, no statement
  m.add_strand(tapered, 3);
  test::TempFile f(".pbrt");
  write_pbrt_curves(f.str(), m, "three strands");
  const std::vector<Curve> curves = catmull_rom_curves(m);
  ASSERT_EQ(curves.size(), 4u);

  const std::vector<Statement> st = statements_of(f.str());
  ASSERT_EQ(st.size(), 3u) << "one for the even strand, one per curve of the tapered one";
  for (const Statement& s : st) {
    EXPECT_CONTAINS(s.text, "Shape \"curve\"");
    EXPECT_CONTAINS(s.text, "\"string type\" [ \"cylinder\" ]");
    EXPECT_CONTAINS(s.text, "\"string basis\" [ \"bezier\" ]");
    ASSERT_EQ(s.width0.size(), 1u);
    ASSERT_EQ(s.width1.size(), 1u);
  }
  // The even strand: 3 · 2 + 1 control points, curve 0's then curve 1's after the shared one.
  ASSERT_EQ(st[0].p.size(), 3u * 7u);
  for (int i = 0; i < 7; ++i) {
    const Vec4f& cp = i < 4 ? curves[0].cp[i] : curves[1].cp[i - 3];
    EXPECT_EQ((Vec3f{st[0].p[3 * i], st[0].p[3 * i + 1], st[0].p[3 * i + 2]}), cp.xyz()) << "point " << i;
  }
  EXPECT_EQ(st[0].width0[0], 1.0f);
  EXPECT_EQ(st[0].width1[0], 1.0f);
  // The tapered strand: each curve alone, widths its end diameters.
  for (int c = 0; c < 2; ++c) {
    const Statement& s = st[1 + c];
    const Curve& curve = curves[2 + c];
    ASSERT_EQ(s.p.size(), 12u);
    for (int i = 0; i < 4; ++i)
      EXPECT_EQ((Vec3f{s.p[3 * i], s.p[3 * i + 1], s.p[3 * i + 2]}), curve.cp[i].xyz()) << "curve " << c;
    EXPECT_EQ(s.width0[0], 2.0f * curve.cp[0].w);
    EXPECT_EQ(s.width1[0], 2.0f * curve.cp[3].w);
  }
  EXPECT_EQ(st[1].width0[0], 0.6f);
  EXPECT_EQ(st[2].width1[0], 0.2f);
}

TEST(PbrtFile, RefusesAnUnwritablePath) {
  HairModel m;
  const Vec4f p[2] = {{0, 0, 0, 1}, {1, 0, 0, 1}};
  m.add_strand(p, 2);
  const std::string bad = "/nonexistent-folder/out.pbrt";
  std::string msg = test::error_of([&] { write_pbrt_curves(bad, m, "x"); });
  EXPECT_CONTAINS(msg, bad);
}

}  // namespace
}  // namespace hb

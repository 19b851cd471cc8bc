// Ray and hit files: round trips, and a file that is not a whole number of
// records (truncated, or not such a file) is one hb::Error naming the offset.
// Cameras: framed from a model's front for either up axis, the y-up default
// unchanged bit for bit, overrides, and refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.h"
#include "core/ray/ray_set.h"
#include "tests/test_files.h"

namespace hb {
namespace {

TEST(RayFiles, RoundTripAndTruncation) {
  std::vector<Ray> rays = {Ray{{1, 2, 3}, {0, 0, 1}}, Ray{{4, 5, 6}, {1, 0, 0}, 0.5f, 9.0f}, Ray{{0, 0, 0}, {0, 1, 0}}};
  std::vector<Hit> hits = {Hit{1.5f, 7, 0}, Hit{}, Hit{2.5f, 0, 0}};
  test::TempFile rf(".rays"), hf(".hits");
  write_rays(rf.str(), rays);
  write_hits(hf.str(), hits);
  std::vector<Ray> back = read_rays(rf.str());
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[1].org, rays[1].org);
  EXPECT_EQ(back[1].tfar, 9.0f);
  std::vector<Hit> hback = read_hits(hf.str());
  ASSERT_EQ(hback.size(), 3u);
  EXPECT_EQ(hback[0].curve, 7u);
  EXPECT_FALSE(hback[1].valid());

  for (const auto& [file, cut, record] : {std::tuple{rf.str(), 5, 32}, std::tuple{hf.str(), 3, 8}}) {
    std::vector<unsigned char> b = test::read_bytes(file);
    b.resize(b.size() - size_t(cut));
    test::write_bytes(file, b);
    try {
      file == rf.str() ? (void)read_rays(file) : (void)read_hits(file);
      ADD_FAILURE() << file << ": a truncated file was read";
    } catch (const Error& e) {
      std::string msg = e.what();
      EXPECT_NE(msg.find("not a whole number of " + std::to_string(record) + "-byte records"), std::string::npos) << msg;
      EXPECT_NE(msg.find("byte offset " + std::to_string(2 * record)), std::string::npos) << msg;
    }
  }
  test::write_bytes(rf.str(), {});
  EXPECT_TRUE(read_rays(rf.str()).empty());
  EXPECT_THROW(read_rays("/nonexistent/rays.bin"), Error);
}

const Box3f kBox{{-1, 2, -3}, {3, 8, 1}};  // centre (1, 5, -1), half diagonal sqrt(4 + 9 + 4)

/// The distance at which the bounding sphere fills a 40° field of view, as frame_bounds computes it.
float framing_distance() {
  return 0.5f * length(kBox.extent()) / std::sin(0.5f * 40.0f * std::numbers::pi_v<float> / 180.0f);
}

TEST(Camera, YUpDefaultIsTheCameraOfEarlierRaySets) {
  // The formula every committed result's rays were made with, spelled out.
  const Camera c = frame_bounds(kBox);
  const Vec3f centre = kBox.center();
  EXPECT_EQ(c.look_at, centre);
  EXPECT_EQ(c.eye, centre + Vec3f(0, 0, framing_distance()));
  EXPECT_EQ(c.up, Vec3f(0, 1, 0));
  EXPECT_EQ(c.fov_deg, 40.0f);
  const Camera d = camera_for(kBox, CameraSpec{});
  EXPECT_EQ(d.eye, c.eye);
  EXPECT_EQ(d.look_at, c.look_at);
  EXPECT_EQ(d.up, c.up);
  EXPECT_EQ(coherent_rays(d, 16, 8).front().dir, coherent_rays(c, 16, 8).front().dir);
}

TEST(Camera, ZUpLooksFromPlusYWithZUp) {
  CameraSpec s;
  s.up_axis = UpAxis::z;
  const Camera c = camera_for(kBox, s);
  EXPECT_EQ(c.up, Vec3f(0, 0, 1));
  EXPECT_EQ(c.look_at, Vec3f(1, 5, -1));
  EXPECT_FLOAT_EQ(c.eye.x, 1.0f);
  EXPECT_FLOAT_EQ(c.eye.y, 5.0f + framing_distance());
  EXPECT_FLOAT_EQ(c.eye.z, -1.0f);
  // The centre pixel's ray looks along −y; the top row's rays rise along +z.
  const std::vector<Ray> rays = coherent_rays(c, 1, 3);
  EXPECT_NEAR(rays[1].dir.y, -1.0f, 1e-6f);
  EXPECT_GT(rays[0].dir.z, 0.1f);
}

TEST(Camera, FrontAndOverrides) {
  CameraSpec s;
  s.front = parse_side("-z");  // where TressFX assets face
  Camera c = camera_for(kBox, s);
  EXPECT_FLOAT_EQ(c.eye.z, -1.0f - framing_distance());
  EXPECT_EQ(c.up, Vec3f(0, 1, 0));
  s.eye = Vec3f(10, 0, 0);
  s.look_at = Vec3f(0, 1, 0);
  s.up = Vec3f(0, 0, -1);
  s.fov_deg = 30;
  c = camera_for(kBox, s);
  EXPECT_EQ(c.eye, Vec3f(10, 0, 0));
  EXPECT_EQ(c.look_at, Vec3f(0, 1, 0));
  EXPECT_EQ(c.up, Vec3f(0, 0, -1));
  EXPECT_EQ(c.fov_deg, 30.0f);
  EXPECT_EQ(parse_side("+x"), Vec3f(1, 0, 0));
  EXPECT_EQ(parse_side("-y"), Vec3f(0, -1, 0));
  EXPECT_EQ(parse_up_axis("z"), UpAxis::z);
}

TEST(Camera, RefusesWhatCannotLook) {
  auto refusal = [](const CameraSpec& s) { return test::error_of([&] { camera_for(kBox, s); }); };
  CameraSpec s;
  s.fov_deg = 0;
  EXPECT_CONTAINS(refusal(s), "field of view");
  s = {};
  s.front = parse_side("+y");
  EXPECT_CONTAINS(refusal(s), "front side is along the up axis");
  s = {};
  s.eye = kBox.center();
  EXPECT_CONTAINS(refusal(s), "the eye is at the point it looks at");
  s = {};
  s.up = Vec3f(0, 0, 3);  // along the default view direction (−z)
  EXPECT_CONTAINS(refusal(s), "up vector");
  EXPECT_CONTAINS(test::error_of([] { parse_side("up"); }), "known: +x, -x, +y, -y, +z, -z");
  EXPECT_CONTAINS(test::error_of([] { parse_up_axis("Y"); }), "known: y, z");
}

}  // namespace
}  // namespace hb

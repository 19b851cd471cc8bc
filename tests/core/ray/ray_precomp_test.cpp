// A ray's validity, coordinate by coordinate (its SSE form reads the six in
// two overlapping loads, so each must be seen by one of them), and its setup
// against the definitions it computes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/ray/ray.h"

namespace hb {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

Ray base() { return Ray{{1, -2, 3}, {0.5f, -0.25f, 1}, 0.0f, kInf}; }

TEST(RayPrecomp, EveryCoordinateThatIsNotFiniteMakesTheRayInvalid) {
  EXPECT_TRUE(RayPrecomp(base()).valid());
  for (int c = 0; c < 6; ++c)
    for (float bad : {kNaN, kInf, -kInf}) {
      Ray r = base();
      (c < 3 ? r.org : r.dir)[c % 3] = bad;
      EXPECT_FALSE(RayPrecomp(r).valid()) << "coordinate " << c << " = " << bad;
    }
  // Large but finite coordinates are valid, however far.
  Ray far = base();
  far.org = {3e38f, -3e38f, 3e38f};
  EXPECT_TRUE(RayPrecomp(far).valid());
}

TEST(RayPrecomp, ItsIntervalAndDirectionLengthMustBeUsable) {
  Ray r = base();
  r.tnear = 2.0f, r.tfar = 1.0f;
  EXPECT_FALSE(RayPrecomp(r).valid());
  r.tnear = 1.0f;  // an empty interval at one point still holds it
  EXPECT_TRUE(RayPrecomp(r).valid());
  r.tnear = kNaN;
  EXPECT_FALSE(RayPrecomp(r).valid());
  r = base(), r.tfar = kNaN;
  EXPECT_FALSE(RayPrecomp(r).valid());
  r = base(), r.dir = {0, 0, 0};
  EXPECT_FALSE(RayPrecomp(r).valid());
  // A direction whose length squared underflows has no finite 1 / |d|.
  r.dir = {1e-30f, 0, 0};
  EXPECT_FALSE(RayPrecomp(r).valid());
  // One whose length squared overflows has a zero 1 / |d|.
  r.dir = {3e30f, 0, 0};
  EXPECT_FALSE(RayPrecomp(r).valid());
}

TEST(RayPrecomp, SetsUpTheFrameAndInversesFromTheDirection) {
  const Ray r = base();
  const RayPrecomp p(r);
  const float len = std::sqrt(0.5f * 0.5f + 0.25f * 0.25f + 1.0f);
  EXPECT_EQ(p.inv_dir_len, 1.0f / len);
  EXPECT_EQ(p.space.vz, Frame::from_z(r.dir).vz);
  EXPECT_EQ(p.space.vx, Frame::from_z(r.dir).vx);
  EXPECT_EQ(p.inv_dir.x, 1.0f / r.dir.x);
  EXPECT_EQ(p.inv_dir.z, 1.0f / r.dir.z);
}

}  // namespace
}  // namespace hb

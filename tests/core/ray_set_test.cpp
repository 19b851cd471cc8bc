// Ray and hit files: round trips, and a file that is not a whole number of
// records (truncated, or not such a file) is one hb::Error naming the offset.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace hb

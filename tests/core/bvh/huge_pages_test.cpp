// Huge pages change where the kernel puts a hierarchy, never what it holds:
// the bytes and the bvh_hash are the same after the call, what is granted is
// whole 2 MiB pages inside the array, and nothing is asked when turned off.
#include <gtest/gtest.h>

#include <sys/utsname.h>

#include <cstdio>
#include <string>

#include "core/bvh/bvh.h"
#include "core/bvh/huge_pages.h"
#include "tests/test_util.h"

namespace hb {
namespace {

constexpr size_t kHuge = size_t(2) << 20;

/// Whether this machine should grant them: THP not "never" and Linux 6.1 or
/// later (MADV_COLLAPSE).
bool kernel_grants_huge_pages() {
  const std::string mode = transparent_hugepage_mode();
  if (mode.empty() || mode.find("[never]") != std::string::npos) return false;
  utsname u{};
  if (::uname(&u) != 0) return false;
  int major = 0, minor = 0;
  if (std::sscanf(u.release, "%d.%d", &major, &minor) != 2) return false;
  return major > 6 || (major == 6 && minor >= 1);
}

struct HugePagesOn {
  HugePagesOn(bool on) : was(huge_pages_enabled()) { set_huge_pages_enabled(on); }
  ~HugePagesOn() { set_huge_pages_enabled(was); }
  bool was;
};

TEST(HugePages, GrantWholePagesInsideTheArrayAndKeepItsBytes) {
  HugePagesOn on(true);
  Rng rng(5);
  std::vector<uint32_t> v(9 * kHuge / sizeof(uint32_t) + 123);
  for (uint32_t& x : v) x = rng.next_u32();
  const std::vector<uint32_t> before = v;
  const size_t granted = use_huge_pages(v);
  EXPECT_EQ(granted % kHuge, 0u);
  EXPECT_LE(granted, v.size() * sizeof(uint32_t));
  // 9 MiB and more hold at least 8 aligned pages wherever the array starts.
  if (kernel_grants_huge_pages()) {
    EXPECT_GE(granted, 8 * kHuge);
  }
  EXPECT_TRUE(v == before);
}

TEST(HugePages, NothingIsAskedWhenOffOrForLessThanAPage) {
  std::vector<uint8_t> big(5 * kHuge, 7), small(kHuge - 1, 7);
  {
    HugePagesOn off(false);
    EXPECT_EQ(use_huge_pages(big), 0u);
  }
  HugePagesOn on(true);
  EXPECT_EQ(use_huge_pages(small), 0u);
  EXPECT_EQ(use_huge_pages(std::vector<uint8_t>{}), 0u);
}

TEST(HugePages, AHierarchyKeepsItsHash) {
  HugePagesOn on(true);
  Rng rng(9);
  Bvh8 bvh;
  bvh.framed_quant_nodes.resize(3 * kHuge / sizeof(FramedQuantNode<8>));
  bvh.leaf_records.resize(5 * kHuge + 77);
  for (uint8_t& b : bvh.leaf_records) b = uint8_t(rng.next_u32());
  bvh.leaf_refs.resize(kHuge);
  auto curves = std::make_shared<std::vector<Curve>>(3 * kHuge / sizeof(Curve));
  for (Curve& c : *curves) c = test::random_curve(rng);
  bvh.curves = curves;
  const uint64_t hash = bvh.hash();
  const size_t granted = bvh.use_huge_pages();
  EXPECT_EQ(granted % kHuge, 0u);
  if (kernel_grants_huge_pages()) {
    EXPECT_GT(granted, 0u);
  }
  EXPECT_EQ(bvh.hash(), hash);
}

}  // namespace
}  // namespace hb

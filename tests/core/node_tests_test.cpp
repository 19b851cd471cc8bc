// The SIMD node tests' occupancy mask: bit i exactly when child i is not an
// empty slot, whatever the other children reference.
#include <gtest/gtest.h>

#include "core/bvh/node_tests.h"

namespace hb {
namespace {

#if defined(__AVX2__)
TEST(NodeTests, LiveChildrenMarksExactlyTheNonEmptySlots) {
  // References of every type, with index bits set high and low.
  const NodeRef used[] = {NodeRef::node(NodeType::aabb, 0), NodeRef::node(NodeType::obb, (uint64_t(1) << 60) - 1),
                          NodeRef::node(NodeType::quant, 12345), NodeRef::leaf(0, 1),
                          NodeRef::leaf((uint64_t(1) << 56) - 1, NodeRef::kMaxLeafSize)};
  for (int pattern = 0; pattern < 16; ++pattern)
    for (int pick = 0; pick < 5; ++pick) {
      NodeRef child[4];
      for (int i = 0; i < 4; ++i)
        if (pattern & (1 << i)) child[i] = used[(pick + i) % 5];
      EXPECT_EQ(detail::live_children(child), pattern) << "pattern " << pattern << " pick " << pick;
    }
}
#endif

}  // namespace
}  // namespace hb

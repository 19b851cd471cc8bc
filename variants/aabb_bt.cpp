// AABB(Bθ): segments at θ, world-space splits only, full-precision AABB nodes.
#include "variants/bvh_variant.h"

namespace hb {

VariantInfo aabb_bt_variant() {
  return bvh_variant("aabb-bt", "AABB(Bθ)", "segments at θ, world-space splits only, full-precision AABB nodes",
                     {.prims = PrimitiveSet::segments, .policy = SplitPolicy::aabb(), .layout = {.quantize = false}});
}

}  // namespace hb

// AABB(B): input curves, world-space splits only, full-precision AABB nodes.
#include "variants/bvh_variant.h"

namespace hb {

VariantInfo aabb_b_variant() {
  return bvh_variant("aabb-b", "AABB(B)", "input curves, world-space splits only, full-precision AABB nodes",
                     {.prims = PrimitiveSet::curves, .policy = SplitPolicy::aabb(), .layout = {.quantize = false}});
}

}  // namespace hb

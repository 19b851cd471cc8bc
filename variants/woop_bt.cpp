// Woop(Bθ): segments at θ, Woop et al. 2014 policy, OBBs wherever the SAH wins.
#include "variants/bvh_variant.h"

namespace hb {

VariantInfo woop_bt_variant() {
  return bvh_variant("woop-bt", "Woop(Bθ)", "segments at θ, Woop et al. 2014 policy, OBBs wherever the SAH wins",
                     {.prims = PrimitiveSet::segments, .policy = SplitPolicy::woop(), .layout = {.quantize = false}});
}

}  // namespace hb

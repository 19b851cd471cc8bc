// InnerOBB(Bθ): ablation: segments at θ, OBBs only at inner nodes, no quantization.
#include "variants/bvh_variant.h"

namespace hb {

VariantInfo inner_obb_bt_variant() {
  return bvh_variant("inner-obb-bt", "InnerOBB(Bθ)", "ablation: segments at θ, OBBs only at inner nodes, no quantization",
                     {.prims = PrimitiveSet::segments, .policy = SplitPolicy::inner_obb(), .layout = {.quantize = false}});
}

}  // namespace hb

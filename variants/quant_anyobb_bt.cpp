// QuantAnyOBB(Bθ): ablation: segments at θ, OBBs anywhere (Woop policy), then quantization.
#include "variants/bvh_variant.h"

namespace hb {

VariantInfo quant_anyobb_bt_variant() {
  return bvh_variant("quant-anyobb-bt", "QuantAnyOBB(Bθ)", "ablation: segments at θ, OBBs anywhere (Woop policy), then quantization",
                     {.prims = PrimitiveSet::segments, .policy = SplitPolicy::woop(), .layout = {.quantize = true}});
}

}  // namespace hb

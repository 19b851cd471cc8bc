// Quant(Bθ): segments at θ, OBBs only at inner nodes, 8-bit quantized AABB nodes (the paper's).
#include "variants/bvh_variant.h"

namespace hb {

VariantInfo quant_bt_variant() {
  return bvh_variant("quant-bt", "Quant(Bθ)", "segments at θ, OBBs only at inner nodes, 8-bit quantized AABB nodes (the paper's)",
                     {.prims = PrimitiveSet::segments, .policy = SplitPolicy::inner_obb(), .layout = {.quantize = true}});
}

}  // namespace hb

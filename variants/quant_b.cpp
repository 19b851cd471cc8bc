// Quant(B): ablation: the Quant policy and layout over the input curves (no pre-subdivision).
#include "variants/bvh_variant.h"

namespace hb {

VariantInfo quant_b_variant() {
  return bvh_variant("quant-b", "Quant(B)", "ablation: the Quant policy and layout over the input curves (no pre-subdivision)",
                     {.prims = PrimitiveSet::curves, .policy = SplitPolicy::inner_obb(), .layout = {.quantize = true}});
}

}  // namespace hb

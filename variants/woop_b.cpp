// Woop(B): input curves, Woop et al. 2014: hair-space splits and clustering, OBBs wherever the SAH wins.
#include "variants/bvh_variant.h"

namespace hb {

VariantInfo woop_b_variant() {
  return bvh_variant("woop-b", "Woop(B)", "input curves, Woop et al. 2014: hair-space splits and clustering, OBBs wherever the SAH wins",
                     {.prims = PrimitiveSet::curves, .policy = SplitPolicy::woop(), .layout = {.quantize = false}});
}

}  // namespace hb

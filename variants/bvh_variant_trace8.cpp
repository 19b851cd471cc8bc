#include "variants/bvh_variant_trace.h"

namespace hb {
template void BvhVariant::finish_build<8>(BvhOf<8>&, const BuildTree&, std::shared_ptr<const std::vector<Curve>>,
                                          unsigned, const LayoutConfig&);
}  // namespace hb

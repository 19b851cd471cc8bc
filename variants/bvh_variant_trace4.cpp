#include "variants/bvh_variant_trace.h"

namespace hb {
template void BvhVariant::finish_build<4>(BvhOf<4>&, const BuildTree&, std::shared_ptr<const std::vector<Curve>>,
                                          unsigned, const LayoutConfig&);
}  // namespace hb

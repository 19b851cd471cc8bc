#include "core/curve/segment.h"

#include <tbb/parallel_for.h>

namespace hb {

std::vector<SegmentRef> subdivide_curves(const std::vector<Curve>& curves, float theta, unsigned max_level) {
  std::vector<uint8_t> level(curves.size());
  tbb::parallel_for(size_t(0), curves.size(), [&](size_t i) {
    level[i] = uint8_t(find_subdivision_level(curves[i], theta, 0, max_level));
  });
  size_t count = 0;
  for (uint8_t s : level) count += size_t(1) << s;
  std::vector<SegmentRef> refs;
  refs.reserve(count);
  for (size_t i = 0; i < curves.size(); ++i)
    for (unsigned d = 0; d < (1u << level[i]); ++d) refs.push_back(SegmentRef::make(i, level[i], d));
  return refs;
}

}  // namespace hb

#include "harness/agreement.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hb {

Agreement compare_hits(std::span<const Hit> a, std::span<const Hit> b, size_t keep_worst) {
  Agreement g;
  g.rays = std::min(a.size(), b.size());
  std::vector<std::pair<float, size_t>> diffs;  // (badness, ray); a hit/miss flip is +inf
  for (size_t i = 0; i < g.rays; ++i) {
    bool ha = a[i].valid(), hb_ = b[i].valid();
    if (ha == hb_) ++g.hit_miss_same;
    if (ha && hb_) {
      ++g.both_hit;
      float rel = std::abs(a[i].t - b[i].t) / std::max(std::abs(a[i].t), 1e-30f);
      g.same_curve += a[i].curve == b[i].curve;
      g.same_t += rel <= 1e-3f;
      g.exact += a[i].curve == b[i].curve && a[i].t == b[i].t;
      if (rel > 0 || a[i].curve != b[i].curve) diffs.push_back({a[i].curve != b[i].curve ? rel + 1.0f : rel, i});
    } else if (!ha && !hb_) {
      ++g.exact;
    } else {
      diffs.push_back({std::numeric_limits<float>::infinity(), i});
    }
  }
  size_t k = std::min(keep_worst, diffs.size());
  std::partial_sort(diffs.begin(), diffs.begin() + long(k), diffs.end(),
                    [](auto& x, auto& y) { return x.first > y.first || (x.first == y.first && x.second < y.second); });
  for (size_t j = 0; j < k; ++j) {
    size_t i = diffs[j].second;
    g.worst.push_back({i, a[i].t, b[i].t, a[i].curve, b[i].curve});
  }
  return g;
}

nlohmann::json Agreement::to_json() const {
  nlohmann::json w = nlohmann::json::array();
  auto t = [](float v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  auto c = [](uint32_t v) { return v == kNoHit ? nlohmann::json(nullptr) : nlohmann::json(v); };
  for (const Worst& x : worst) w.push_back({{"ray", x.ray}, {"t_a", t(x.t_a)}, {"t_b", t(x.t_b)}, {"curve_a", c(x.curve_a)}, {"curve_b", c(x.curve_b)}});
  return {{"rays", rays},
          {"hit_miss_agreement", hit_miss_rate()},
          {"both_hit", both_hit},
          {"same_curve_of_common_hits", curve_rate()},
          {"same_t_of_common_hits", t_rate()},
          {"exact", exact_rate()},
          {"worst", w}};
}

}  // namespace hb

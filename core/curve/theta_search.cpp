#include "core/curve/theta_search.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>

#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include "core/error.h"

namespace hb {

SegmentCounter::SegmentCounter(const std::vector<Curve>& curves, unsigned max_level) : thresholds_(curves.size()), max_level_(max_level) {
  tbb::parallel_for(size_t(0), curves.size(),
                    [&](size_t i) { thresholds_[i] = subdivision_thresholds(curves[i], max_level); });
  for (const auto& t : thresholds_) coarsest_ = std::max(coarsest_, t[0]);
}

size_t SegmentCounter::count(float theta) const {
  return tbb::parallel_reduce(
      tbb::blocked_range<size_t>(0, thresholds_.size(), 4096), size_t(0),
      [&](const tbb::blocked_range<size_t>& r, size_t n) {
        for (size_t i = r.begin(); i != r.end(); ++i) {
          unsigned level = 0;
          for (float t : thresholds_[i]) level += t > theta ? 1 : 0;
          n += size_t(1) << level;
        }
        return n;
      },
      std::plus<>());
}

size_t SegmentCounter::finest_count() const { return count(std::numeric_limits<float>::denorm_min()); }

float SegmentCounter::finest_theta_with_at_most(size_t segments) const {
  // Positive floats order as their bit patterns, so bisecting the patterns
  // ends on adjacent floats: the exact step, in at most 31 counts.
  uint32_t lo = std::bit_cast<uint32_t>(std::numeric_limits<float>::denorm_min());
  if (count(std::bit_cast<float>(lo)) <= segments) return std::bit_cast<float>(lo);
  uint32_t hi = std::bit_cast<uint32_t>(coarsest_);  // count(coarsest_) = curves() ≤ segments
  while (hi - lo > 1) {  // count(lo) > segments ≥ count(hi)
    uint32_t mid = lo + (hi - lo) / 2;
    (count(std::bit_cast<float>(mid)) <= segments ? hi : lo) = mid;
  }
  return std::bit_cast<float>(hi);
}

ThetaForCount theta_for_segments_per_curve(const SegmentCounter& counter, double per_curve) {
  const size_t n = counter.curves(), finest = counter.finest_count();
  if (n == 0) throw Error("segments per curve: the model has no curves");
  const double target = per_curve * double(n);
  if (!(per_curve >= 1) || !(target <= double(finest))) {
    std::ostringstream msg;
    msg << "segments per curve " << per_curve << ": Algorithm 1 gives between 1 (θ ≥ the largest d_max) and "
        << double(finest) / double(n) << " (θ → 0, at most 2^" << counter.max_level()
        << " per curve) on this model of " << n << " curves";
    throw Error(msg.str());
  }
  if (finest == n) return {1.0f, n};  // no curve bends: every θ > 0 gives B
  // The count steps at θ_hi from above the target (just below θ_hi) to at or
  // below it (θ_hi itself); θ below the finest count's step all give it.
  const float theta_hi = counter.finest_theta_with_at_most(size_t(target));
  const size_t at_most = counter.count(theta_hi);
  if (at_most == finest) return {counter.finest_theta_with_at_most(finest - 1) / 2, finest};
  const size_t above = counter.count(std::nextafter(theta_hi, 0.0f));
  if (target - double(at_most) <= double(above) - target) return {theta_hi, at_most};
  if (above == finest) return {theta_hi / 2, above};
  return {counter.finest_theta_with_at_most(above), above};
}

}  // namespace hb

// The timing loop: interleaved repetitions over thread counts run in the
// promised order, each under its own thread limit, and give one result per count.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <chrono>
#include <thread>
#include <tuple>
#include <utility>

#include "harness/trace_run.h"

namespace hb {
namespace {

/// A variant that traces nothing and logs (counted?, thread limit in force) per call.
class LoggingVariant final : public Variant {
 public:
  mutable std::vector<std::pair<bool, int>> log;
  void build(std::shared_ptr<const std::vector<Curve>>, const VariantParams&) override {}
  void trace(std::span<const Ray>, std::span<Hit> hits) const override { record(false, hits); }
  std::optional<TraversalCounters> trace_counted(std::span<const Ray>, std::span<Hit> hits) const override {
    record(true, hits);
    return TraversalCounters{};
  }
  const BuildReport& report() const override { return report_; }

 private:
  void record(bool counted, std::span<Hit> hits) const {
    log.emplace_back(counted, int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)));
    for (Hit& h : hits) h = Hit{};
  }
  BuildReport report_;
};

TEST(TraceRun, InterleavedRepetitionsAlternateThreadCountsAfterEveryWarmup) {
  LoggingVariant v;
  std::vector<Ray> rays(3);
  const unsigned counts[] = {2, 1};
  std::vector<TraceResult> r = trace_rays_interleaved(v, rays, {.warmup = 2, .repetitions = 3}, counts);

  ASSERT_EQ(r.size(), 2u);
  for (const TraceResult& x : r) {
    EXPECT_EQ(x.seconds.size(), 3u);
    EXPECT_EQ(x.traces, std::vector<unsigned>(3, 1u));
    EXPECT_EQ(x.hits.size(), rays.size());
    EXPECT_TRUE(x.counters.has_value());
  }
  const std::vector<std::pair<bool, int>> expected = {
      {false, 2}, {false, 2}, {false, 1}, {false, 1},  // warmup at each count
      {false, 2}, {false, 1}, {false, 2}, {false, 1}, {false, 2}, {false, 1},  // timed, interleaved
      {true, 2},  {true, 1}};                                                  // one counting pass each
  EXPECT_EQ(v.log, expected);
}

TEST(TraceRun, APairedVariantRunsBesideEveryPassAtItsCountInTurns) {
  // Two variants logging into one list: each call appends (variant, counted?, thread limit).
  std::vector<std::tuple<char, bool, int>> calls;
  struct Tagged final : Variant {
    char tag;
    std::vector<std::tuple<char, bool, int>>* calls;
    Tagged(char t, std::vector<std::tuple<char, bool, int>>* c) : tag(t), calls(c) {}
    void build(std::shared_ptr<const std::vector<Curve>>, const VariantParams&) override {}
    void trace(std::span<const Ray>, std::span<Hit>) const override { log(false); }
    std::optional<TraversalCounters> trace_counted(std::span<const Ray>, std::span<Hit>) const override {
      log(true);
      return TraversalCounters{};
    }
    const BuildReport& report() const override { return report_; }
    void log(bool counted) const {
      calls->emplace_back(tag, counted,
                          int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)));
    }
    BuildReport report_;
  };
  Tagged v('v', &calls), e('e', &calls);
  std::vector<Ray> rays(3);
  const unsigned counts[] = {2, 1};
  PairedSeries paired{&e, {}};
  std::vector<TraceResult> r = trace_rays_interleaved(v, rays, {.warmup = 1, .repetitions = 2}, counts, &paired);
  ASSERT_EQ(paired.seconds.size(), 2u);
  EXPECT_EQ(paired.seconds[0].size(), 2u);
  EXPECT_EQ(paired.seconds[1].size(), 2u);
  const std::vector<std::tuple<char, bool, int>> expected = {
      {'v', false, 2}, {'e', false, 2}, {'v', false, 1}, {'e', false, 1},  // warmup
      {'v', false, 2}, {'e', false, 2}, {'v', false, 1}, {'e', false, 1},  // repetition 0
      {'e', false, 2}, {'v', false, 2}, {'e', false, 1}, {'v', false, 1},  // repetition 1: the pair in turn
      {'v', true, 2},  {'v', true, 1}};                                    // v's counting passes only
  EXPECT_EQ(calls, expected);
}

TEST(TraceRun, OneCountGivesWhatTheSingleSeriesGives) {
  LoggingVariant v;
  std::vector<Ray> rays(5);
  const unsigned counts[] = {1};
  std::vector<TraceResult> r = trace_rays_interleaved(v, rays, {.warmup = 1, .repetitions = 4}, counts);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].seconds.size(), 4u);
  const auto interleaved_log = v.log;
  v.log.clear();
  with_threads(1, [&] { trace_rays(v, rays, {.warmup = 1, .repetitions = 4}); });
  EXPECT_EQ(v.log, interleaved_log);
}

TEST(TraceRun, AMinimumPassDurationRepeatsTheTraceAndTimesOne) {
  // Each trace sleeps 1 ms, so a pass of at least 20 ms takes up to 20 traces;
  // how many depends on the machine, what must hold does not.
  struct Sleeping final : Variant {
    mutable unsigned traces = 0;
    void build(std::shared_ptr<const std::vector<Curve>>, const VariantParams&) override {}
    void trace(std::span<const Ray>, std::span<Hit>) const override {
      ++traces;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    std::optional<TraversalCounters> trace_counted(std::span<const Ray>, std::span<Hit>) const override {
      return TraversalCounters{};
    }
    const BuildReport& report() const override { return report_; }
    BuildReport report_;
  };
  Sleeping v, e;
  std::vector<Ray> rays(2);
  const unsigned counts[] = {1};
  const PassTiming t{.warmup = 1, .repetitions = 3, .min_pass_seconds = 0.02};
  PairedSeries paired{&e, {}};
  const double slack = 1 - 1e-9;  // (s / n) * n may round below s
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<TraceResult> r = trace_rays_interleaved(v, rays, t, counts, &paired);
  const double whole = seconds_since(t0);
  ASSERT_EQ(r[0].seconds.size(), 3u);
  ASSERT_EQ(r[0].traces.size(), 3u);
  ASSERT_EQ(paired.traces[0].size(), 3u);
  unsigned timed = 0, paired_timed = 0;
  double passes = 0;
  for (size_t i = 0; i < 3; ++i) {
    // Each pass, ours and the paired one, lasted the minimum to within half a trace, and its
    // seconds are of one trace.
    EXPECT_GE(r[0].seconds[i] * (r[0].traces[i] + 0.5), t.min_pass_seconds * slack);
    EXPECT_GE(paired.seconds[0][i] * (paired.traces[0][i] + 0.5), t.min_pass_seconds * slack);
    EXPECT_GE(r[0].seconds[i], 0.001);
    timed += r[0].traces[i];
    paired_timed += paired.traces[0][i];
    passes += r[0].seconds[i] * r[0].traces[i] + paired.seconds[0][i] * paired.traces[0][i];
  }
  EXPECT_LE(passes, whole);  // seconds are one trace's, not the pass's: n of them fit in the call
  EXPECT_EQ(v.traces, t.warmup + timed);  // every trace is counted in some pass
  EXPECT_EQ(e.traces, t.warmup + paired_timed);

  v.traces = 0;
  TraceResult once = trace_rays(v, rays, {.warmup = 0, .repetitions = 2, .min_pass_seconds = 0.003});
  EXPECT_EQ(v.traces, once.traces[0] + once.traces[1]);
  for (size_t i = 0; i < 2; ++i) EXPECT_GE(once.seconds[i] * (once.traces[i] + 0.5), 0.003 * slack);
}

}  // namespace
}  // namespace hb

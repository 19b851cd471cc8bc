// How a sweep or `hairbench trace` times a ray set (harness/trace_run.h runs it).
#pragma once

namespace hb {

/// A timed pass traces the ray set once, or again and again until the pass has
/// lasted `min_pass_seconds` (to within half a trace); its seconds are those of
/// one trace (the pass's mean). A pass of a few milliseconds is otherwise at the mercy of one hiccup
/// of a shared machine (docs/performance.md, 2026-12-23).
struct PassTiming {
  unsigned warmup = 0;       ///< untimed passes first
  unsigned repetitions = 1;  ///< timed passes
  double min_pass_seconds = 0;
};

}  // namespace hb

// Progress of long work on stderr: on a terminal one live line (item,
// done/total, elapsed, ETA) rewritten in place; otherwise one plain line per
// finished item, so logs of batch jobs stay readable.
#pragma once

#include <chrono>
#include <cstddef>
#include <string>

namespace hb {

class Progress {
 public:
  explicit Progress(size_t total);
  /// Shows that `item` has started.
  void start(const std::string& item);
  /// Marks the current item finished, with a short result (e.g. "1.9 MRPS").
  void finish(const std::string& result);
  /// A message that must not be overwritten by the live line.
  void note(const std::string& message);
  /// Ends the live line.
  void done();

 private:
  std::string status(size_t shown_done) const;
  size_t total_, done_ = 0;
  bool tty_;
  std::string item_;
  std::chrono::steady_clock::time_point t0_;
};

/// "1:05" or "1:02:05".
std::string clock_text(double seconds);

}  // namespace hb

#include "harness/progress.h"

#include <unistd.h>

#include <cstdio>

#include "variants/variant.h"

namespace hb {

std::string clock_text(double seconds) {
  long s = long(seconds + 0.5);
  char buf[32];
  if (s >= 3600) std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  else std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}

Progress::Progress(size_t total) : total_(total), tty_(::isatty(2)), t0_(std::chrono::steady_clock::now()) {}

std::string Progress::status(size_t shown_done) const {
  double elapsed = seconds_since(t0_);
  std::string eta = done_ ? clock_text(elapsed / double(done_) * double(total_ - done_)) : "?";
  return "[" + std::to_string(shown_done) + "/" + std::to_string(total_) + "] " + item_ + "  elapsed " +
         clock_text(elapsed) + ", ETA " + eta;
}

void Progress::start(const std::string& item) {
  item_ = item;
  if (tty_) std::fprintf(stderr, "\r\033[K%s", status(done_ + 1).c_str());
}

void Progress::finish(const std::string& result) {
  ++done_;
  if (tty_) std::fprintf(stderr, "\r\033[K%s: %s", status(done_).c_str(), result.c_str());
  else std::fprintf(stderr, "%s: %s\n", status(done_).c_str(), result.c_str());
  std::fflush(stderr);
}

void Progress::note(const std::string& message) {
  std::fprintf(stderr, tty_ ? "\r\033[K%s\n" : "%s\n", message.c_str());
  std::fflush(stderr);
}

void Progress::done() {
  if (tty_) std::fprintf(stderr, "\n");
}

}  // namespace hb

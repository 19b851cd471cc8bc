// The process's memory: its resident size and peak (for build_peak_mem), and
// the limit that turns running out of memory into a clear error instead of a
// process killed by the kernel.
//
// The limit is RLIMIT_DATA, which Linux (4.7 and later) applies to every
// private writable mapping, so malloc, TBB and Embree all see a failed
// allocation (std::bad_alloc, RTC_ERROR_OUT_OF_MEMORY) once the process would
// pass it. The default is 95 % of MemAvailable when the program starts: a
// build that needs more stops with a message naming the limit before the
// machine runs out of memory (this VM has no swap; the OOM killer would
// otherwise end the process without a word).
#pragma once

#include <cstdint>
#include <new>
#include <string>

#include "core/error.h"

namespace hb {

/// A field of /proc/self/status in bytes ("VmRSS:", "VmHWM:"); 0 if absent.
uint64_t status_bytes(const std::string& field);

/// Resets the kernel's peak-RSS mark of this process (Linux: clear_refs 5),
/// after handing the allocator's free memory back to the system
/// (malloc_trim). Without that, a build that reuses memory an earlier one
/// freed would add nothing to the resident size and its peak would read near
/// zero: a sweep's later builds would look free.
void reset_peak_rss();

/// MemAvailable of /proc/meminfo in bytes; 0 if unknown.
uint64_t available_memory();

/// Parses a size: "auto" (95 % of MemAvailable), "off", or a number with an
/// optional K, M, G or T suffix (powers of 1024). Throws hb::Error otherwise.
/// Returns the limit in bytes, 0 for "off".
uint64_t parse_memory_limit(const std::string& spec);

/// Applies the limit (0 = none). Builds with AddressSanitizer cannot take one
/// (its shadow memory is a huge writable mapping), so there it is a no-op and
/// memory_limit() stays 0.
void set_memory_limit(uint64_t bytes);

/// The limit in force (bytes), 0 if none.
uint64_t memory_limit();

/// Whether set_memory_limit can take effect in this build.
bool memory_limit_supported();

/// "12.3 GiB", or "400 MiB" below 1 GiB
std::string format_bytes(uint64_t bytes);

/// The message printed for std::bad_alloc: what ran out, the limit in force
/// and what to do about it. `doing` names the work ("building quant-bt ..."),
/// may be empty.
std::string out_of_memory_message(const std::string& doing);

/// Out of memory, with the work that ran out named: the command line exits 3.
struct OutOfMemory : Error {
  using Error::Error;
};

/// Runs f; a std::bad_alloc from it becomes OutOfMemory naming `doing`
/// ("building quant-bt θ=0.015 over 250800 curves").
template <class F>
void naming_out_of_memory(const std::string& doing, F&& f) {
  try {
    f();
  } catch (const std::bad_alloc&) {
    throw OutOfMemory(out_of_memory_message(doing));
  }
}

}  // namespace hb

#include "core/bvh/huge_pages.h"

#include <atomic>
#include <cstdint>
#include <fstream>

#if defined(__linux__)
#include <sys/mman.h>
#ifndef MADV_COLLAPSE
#define MADV_COLLAPSE 25  // Linux 6.1; older headers lack it, older kernels refuse it
#endif
#endif

namespace hb {

namespace {
std::atomic<bool> g_enabled{true};
constexpr uintptr_t kHugePage = uintptr_t(2) << 20;
}  // namespace

bool huge_pages_enabled() { return g_enabled.load(std::memory_order_relaxed); }
void set_huge_pages_enabled(bool on) { g_enabled.store(on, std::memory_order_relaxed); }

std::string transparent_hugepage_mode() {
  std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string mode;
  std::getline(in, mode);
  return mode;
}

size_t use_huge_pages(const void* p, size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (!huge_pages_enabled() || bytes < kHugePage) return 0;
  const uintptr_t begin = (uintptr_t(p) + kHugePage - 1) & ~(kHugePage - 1);
  const uintptr_t end = (uintptr_t(p) + bytes) & ~(kHugePage - 1);
  if (end <= begin) return 0;
  void* first = reinterpret_cast<void*>(begin);
  if (madvise(first, end - begin, MADV_HUGEPAGE) != 0) return 0;
  // Without the collapse the pages already written stay small until
  // khugepaged gets to them, which may be never within a benchmark.
  if (madvise(first, end - begin, MADV_COLLAPSE) != 0) return 0;
  return end - begin;
#else
  (void)p;
  (void)bytes;
  return 0;
#endif
}

}  // namespace hb

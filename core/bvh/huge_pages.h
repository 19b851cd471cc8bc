// Backing a finished hierarchy's arrays with 2 MiB pages. An incoherent ray
// touches a new 4 KiB page at nearly every node and leaf of a structure of
// hundreds of MB, far more pages than the TLB holds; Embree asks Linux for
// huge pages for its BVH by default (its "hugepages" device setting), and so
// do we, so both pay the same page walks.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace hb {

/// Asks the kernel to back the 2 MiB-aligned pages inside [p, p + bytes) with
/// huge pages now (madvise MADV_HUGEPAGE, then MADV_COLLAPSE). Returns the
/// bytes it was granted; 0 where the kernel refuses (no THP, other OS), which
/// changes speed only, never a result.
size_t use_huge_pages(const void* p, size_t bytes);

template <class T>
size_t use_huge_pages(const std::vector<T>& v) {
  return use_huge_pages(v.data(), v.size() * sizeof(T));
}

/// Whether use_huge_pages asks at all (default on): `hairbench --huge-pages
/// off` turns it off for ours and Embree's alike, to measure what it buys.
bool huge_pages_enabled();
void set_huge_pages_enabled(bool on);

/// The kernel's transparent-huge-page policy as it states it, e.g.
/// "always [madvise] never" (the bracket is the mode); empty where unknown.
std::string transparent_hugepage_mode();

}  // namespace hb

// Front-to-back order of the children a node visit found: the nearest is
// visited next without a push, the others pushed far to near, ties in child
// order.
#pragma once

#include <bit>
#include <cstdint>

#include "core/bvh/traverse/stack.h"

namespace hb::detail {

/// Sort key of found child i: its entry distance's bits made to order as
/// unsigned integers (−0 taken as +0, which `<` does not tell apart), then i,
/// so keys order as a stable sort by entry orders the children.
inline uint64_t entry_key(float entry, int i) {
  const uint32_t b = std::bit_cast<uint32_t>(entry + 0.0f);
  const uint32_t ordered = b ^ (uint32_t(int32_t(b) >> 31) | 0x80000000u);
  return uint64_t(ordered) << 32 | uint32_t(i);
}
/// Keys in ascending order by a sorting network (for 4 and 8 keys; a fixed
/// sequence of compare-exchanges, without branches to mispredict). The swap
/// is a mask: GCC 12 at -O3 compiles std::min and std::max of two keys to a
/// compare and a conditional jump, which mispredicts on random distances.
template <int N>
[[gnu::always_inline]] inline void sort_keys(uint64_t (&k)[N]) {
  static_assert(N == 4 || N == 8);
  auto cx = [&](int i, int j) __attribute__((always_inline)) {
    const uint64_t a = k[i], b = k[j];
    const uint64_t swap = (a ^ b) & (uint64_t(0) - uint64_t(b < a));
    k[i] = a ^ swap, k[j] = b ^ swap;
  };
  if constexpr (N == 4) {
    cx(0, 1), cx(2, 3), cx(0, 2), cx(1, 3), cx(1, 2);
  } else {
    cx(0, 2), cx(1, 3), cx(4, 6), cx(5, 7), cx(0, 4), cx(1, 5), cx(2, 6), cx(3, 7), cx(0, 1), cx(2, 3);
    cx(4, 5), cx(6, 7), cx(2, 4), cx(3, 5), cx(1, 4), cx(3, 6), cx(1, 2), cx(3, 4), cx(5, 6);
  }
}

/// Pushes all found children but the nearest (push(c)), far to near, and
/// makes the nearest the next node (go_to(c)); false when none was found.
/// One or two children, the most common cases, go without the sort; three or
/// more by a sorting network of 4 keys, or of 8 at width 8 (keys past f.n the
/// largest), which has no branches to mispredict.
template <int W, class Push, class GoTo>
[[gnu::always_inline]] inline bool order_children(const Found<W>& f, Push&& push, GoTo&& go_to) {
  if (f.n == 1) {
    go_to(0);
    return true;
  }
  if (f.n == 2) {
    const int near = f.entry[1] < f.entry[0] ? 1 : 0;
    push(1 - near);
    go_to(near);
    return true;
  }
  if (f.n > 0) {
    auto order = [&]<int N>() __attribute__((always_inline)) {
      uint64_t key[N];
      for (int i = 0; i < N; ++i) key[i] = i < f.n ? entry_key(f.entry[i], i) : ~uint64_t(0);
      sort_keys(key);
      for (int i = f.n - 1; i > 0; --i) push(int(uint32_t(key[i])));
      go_to(int(uint32_t(key[0])));
    };
    if (W == 8 && f.n > 4) order.template operator()<8>();
    else order.template operator()<4>();
    return true;
  }
  return false;
}

}  // namespace hb::detail

#include "core/bvh/bvh.h"

#include "core/bvh/huge_pages.h"

namespace hb {

namespace {
void fnv(uint64_t& h, const void* data, size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ull;
  }
}
template <class T>
void fnv_vec(uint64_t& h, const std::vector<T>& v) {
  uint64_t n = v.size();
  fnv(h, &n, sizeof n);
  fnv(h, v.data(), v.size() * sizeof(T));
}
}  // namespace

template <int W>
size_t BvhOf<W>::use_huge_pages() const {
  size_t granted = hb::use_huge_pages(aabb_nodes) + hb::use_huge_pages(obb_nodes) + hb::use_huge_pages(obb4_nodes) +
                   hb::use_huge_pages(quant_nodes) + hb::use_huge_pages(framed_quant_nodes) +
                   hb::use_huge_pages(quant_obb_nodes) +
                   hb::use_huge_pages(leaf_refs) + hb::use_huge_pages(leaf_records) +
                   hb::use_huge_pages(curve_ids);
  if (curves) granted += hb::use_huge_pages(*curves);
  return granted;
}

template <int W>
uint64_t BvhOf<W>::hash() const {
  uint64_t h = 0xcbf29ce484222325ull;
  fnv_vec(h, aabb_nodes);
  fnv_vec(h, obb_nodes);
  if (!obb4_nodes.empty()) fnv_vec(h, obb4_nodes);  // 4-wide hierarchies keep their hashes
  fnv_vec(h, quant_nodes);
  if (!framed_quant_nodes.empty()) fnv_vec(h, framed_quant_nodes);  // other layouts keep their hashes
  if (!quant_obb_nodes.empty()) fnv_vec(h, quant_obb_nodes);
  fnv_vec(h, leaf_refs);
  if (!leaf_records.empty()) fnv_vec(h, leaf_records);  // the paper's layouts keep their hashes
  fnv_vec(h, curve_ids);
  fnv(h, &root, sizeof root);
  return h;
}

template struct BvhOf<4>;
template struct BvhOf<8>;

}  // namespace hb

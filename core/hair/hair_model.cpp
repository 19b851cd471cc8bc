#include "core/hair/hair_model.h"

namespace hb {

size_t HairModel::curve_count() const {
  size_t n = 0;
  for (size_t k = 0; k < strand_count(); ++k) n += strand_size(k) >= 2 ? strand_size(k) - 1 : 0;
  return n;
}

Box3f HairModel::bounds() const {
  Box3f b;
  for (const Vec4f& p : points) {
    b.extend(p.xyz() - Vec3f(p.w));
    b.extend(p.xyz() + Vec3f(p.w));
  }
  return b;
}

void HairModel::add_strand(const Vec4f* pts, size_t n) {
  points.insert(points.end(), pts, pts + n);
  strand_begin.push_back(uint32_t(points.size()));
}

std::vector<Curve> catmull_rom_curves(const HairModel& model) {
  std::vector<Curve> curves;
  curves.reserve(model.curve_count());
  for (size_t k = 0; k < model.strand_count(); ++k) {
    const Vec4f* p = model.points.data() + model.strand_begin[k];
    const long n = long(model.strand_size(k));
    auto at = [&](long i) { return p[std::clamp(i, 0L, n - 1)]; };
    for (long i = 0; i + 1 < n; ++i) {
      Curve c;
      c.cp[0] = at(i);
      c.cp[1] = at(i) + (at(i + 1) - at(i - 1)) * (1.0f / 6.0f);
      c.cp[2] = at(i + 1) - (at(i + 2) - at(i)) * (1.0f / 6.0f);
      c.cp[3] = at(i + 1);
      curves.push_back(c);
    }
  }
  return curves;
}

}  // namespace hb

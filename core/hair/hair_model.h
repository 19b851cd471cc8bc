// The in-memory hair model: strands of points (x, y, z, radius), and their
// conversion to connected cubic Bézier curves by uniform Catmull-Rom.
#pragma once

#include <cstdint>
#include <vector>

#include "core/curve/bezier.h"
#include "core/math/vec.h"

namespace hb {

struct HairModel {
  std::vector<Vec4f> points;          ///< every strand's points in order; w is the radius
  std::vector<uint32_t> strand_begin{0};  ///< strand k owns points [strand_begin[k], strand_begin[k+1])

  size_t strand_count() const { return strand_begin.size() - 1; }
  size_t strand_size(size_t k) const { return strand_begin[k + 1] - strand_begin[k]; }
  /// A strand of p points gives p − 1 curves (none for p < 2).
  size_t curve_count() const;
  Box3f bounds() const;  ///< of the points, grown by their radius
  void add_strand(const Vec4f* pts, size_t n);
};

/// Connected cubic Béziers through every strand, numbered strand by strand in
/// file order (that number is the curve index hits report). Curve i of a strand
/// joins p[i] and p[i+1] with uniform Catmull-Rom tangents, end points repeated:
///   b0 = p[i], b1 = p[i] + (p[i+1] − p[i−1]) / 6,
///   b2 = p[i+1] − (p[i+2] − p[i]) / 6, b3 = p[i+1]   (radius likewise).
std::vector<Curve> catmull_rom_curves(const HairModel& model);

}  // namespace hb

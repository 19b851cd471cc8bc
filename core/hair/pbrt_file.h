// A model as pbrt-v4 scene text: Shape "curve" statements of the cubic
// Béziers the suite traces (catmull_rom_curves), to Include in a pbrt scene
// and render the same geometry there.
//
// pbrt-v4's curve takes "point3 P" with 3n + 1 control points for n connected
// Bézier segments, and "float width0" / "float width1" (diameters) that it
// interpolates linearly over the segments. So a strand of one radius is one
// statement of all its curves; a strand whose radius varies is one statement
// per curve, whose widths are exactly that curve's end diameters.
#pragma once

#include <string>

#include "core/hair/hair_model.h"

namespace hb {

/// Writes `m` as pbrt-v4 text ("cylinder" curves, "bezier" basis, degree 3),
/// with `comment` as its first line (after "# "). Numbers are written in the
/// shortest form that reads back to the same float. Throws hb::Error when the
/// file cannot be written.
void write_pbrt_curves(const std::string& path, const HairModel& m, const std::string& comment);

}  // namespace hb

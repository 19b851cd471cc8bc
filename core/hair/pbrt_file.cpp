#include "core/hair/pbrt_file.h"

#include <charconv>
#include <fstream>
#include <vector>

#include "core/error.h"
#include "core/hair/file_io.h"

namespace hb {
namespace {

void put_number(std::string& out, float v) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof(buf), v);
  out.append(buf, end);
}

/// One Shape statement: control points `cp[0 … count)` (3n + 1 of them) and the end diameters.
void put_shape(std::string& out, const Vec4f* cp, size_t count, float width0, float width1) {
  out += "Shape \"curve\" \"string type\" [ \"cylinder\" ] \"string basis\" [ \"bezier\" ] \"integer degree\" [ 3 ]\n"
         "    \"point3 P\" [";
  for (size_t i = 0; i < count; ++i)
    for (float c : {cp[i].x, cp[i].y, cp[i].z}) {
      out += ' ';
      put_number(out, c);
    }
  out += " ]\n    \"float width0\" [ ";
  put_number(out, width0);
  out += " ] \"float width1\" [ ";
  put_number(out, width1);
  out += " ]\n";
}

}  // namespace

void write_pbrt_curves(const std::string& path, const HairModel& m, const std::string& comment) {
  const std::vector<Curve> curves = catmull_rom_curves(m);
  std::string out = "# " + comment + "\n";
  std::vector<Vec4f> cp;  // a strand's 3n + 1 control points
  size_t first = 0;       // index of the strand's first curve
  for (size_t k = 0; k < m.strand_count(); ++k) {
    const size_t n = m.strand_size(k) >= 2 ? m.strand_size(k) - 1 : 0;
    if (n == 0) continue;
    const Vec4f* p = m.points.data() + m.strand_begin[k];
    bool one_radius = true;
    for (size_t i = 1; i <= n; ++i) one_radius = one_radius && p[i].w == p[0].w;
    if (one_radius) {
      cp.assign(1, curves[first].cp[0]);
      for (size_t c = first; c < first + n; ++c) cp.insert(cp.end(), curves[c].cp.begin() + 1, curves[c].cp.end());
      put_shape(out, cp.data(), cp.size(), 2.0f * p[0].w, 2.0f * p[0].w);
    } else {
      for (size_t c = first; c < first + n; ++c)
        put_shape(out, curves[c].cp.data(), 4, 2.0f * curves[c].cp[0].w, 2.0f * curves[c].cp[3].w);
    }
    first += n;
  }
  std::ofstream f(path, std::ios::trunc);
  if (!f) fail(path, "cannot open .pbrt file for writing");
  f << out;
  f.close();
  if (!f) fail(path, "write error");
}

}  // namespace hb

#include "core/hair/load.h"

#include <cctype>
#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "core/hair/densify.h"
#include "core/hair/hair_file.h"
#include "core/hair/tfx_file.h"

namespace hb {

HairModel load_model(const std::string& path, const LoadOptions& options) {
  if (!(std::isfinite(options.radius) && options.radius >= 0.0f))
    throw Error(path + ": the radius option is " + std::to_string(options.radius) +
                "; it must be finite and ≥ 0 (0 keeps a .hair file's thickness)");
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));

  HairModel m;
  if (ext == ".hair") {
    m = read_hair(path);
    if (options.radius > 0.0f)
      for (Vec4f& p : m.points) p.w = options.radius;
  } else if (ext == ".tfx") {
    m = read_tfx(path, options.radius);
  } else {
    throw Error(path + ": unknown model file extension \"" + ext + "\" (known: .hair, .tfx)");
  }

  if (options.densify > 0) {
    DensifyOptions d;
    d.per_guide = options.densify;
    d.seed = options.seed;
    m = densify(m, d);
  }
  if (m.curve_count() == 0)
    throw Error(path + ": empty model (" + std::to_string(m.strand_count()) +
                " strands, none with two or more points, so no curves)");
  return m;
}

}  // namespace hb

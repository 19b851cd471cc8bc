#include "core/hair/load.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/hair/densify.h"
#include "core/hair/file_io.h"
#include "core/hair/hair_file.h"
#include "core/hair/hairsalon_file.h"
#include "core/hair/tfx_file.h"
#include "core/hair/tfx_text_file.h"

namespace hb {
namespace {

constexpr const char* kKnownFormats =
    "known: Cem Yuksel .hair (magic \"HAIR\"), TressFX 4 or 3 binary .tfx (version float 4.x or 3.x at "
    "byte offset 0), TressFX 2 text (a \"version 2.x\" first line), USC-HairSalon .data (by extension)";

}  // namespace

const char* model_format_name(ModelFormat f) {
  switch (f) {
    case ModelFormat::hair: return "hair";
    case ModelFormat::tfx4: return "tfx4";
    case ModelFormat::tfx3: return "tfx3";
    case ModelFormat::tfx_text: return "tfx2-text";
    case ModelFormat::hairsalon: return "hairsalon";
  }
  return "?";
}

ModelFormat detect_model_format(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail(path, "is a directory, not a model file");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open model file for reading");
  // Enough for every signature: the magic, the version float, a text header line.
  char head[64] = {};
  in.read(head, sizeof(head));
  const size_t n = size_t(in.gcount());
  if (n == 0) fail(path, "empty file (0 bytes), not a model; " + std::string(kKnownFormats));
  const auto* bytes = reinterpret_cast<const unsigned char*>(head);

  if (n >= 4 && std::memcmp(head, "HAIR", 4) == 0) return ModelFormat::hair;
  if (n >= 4) {
    const float version = load_f32(bytes);
    if (version >= 4.0f && version < 5.0f) return ModelFormat::tfx4;
    if (version >= 3.0f && version < 4.0f) return ModelFormat::tfx3;
  }
  if (looks_like_tfx_text(std::string(head, n))) return ModelFormat::tfx_text;
  if (lower_extension(path) == ".data") return ModelFormat::hairsalon;

  std::string shown;
  for (size_t i = 0; i < std::min<size_t>(n, 8); ++i) {
    char hex[4];
    std::snprintf(hex, sizeof(hex), "%02x", bytes[i]);
    shown += (i ? " " : "") + std::string(hex);
  }
  fail(path, "unknown model format (the bytes at byte offset 0 are " + shown + "); " + kKnownFormats);
}

HairModel load_model(const std::string& path, const LoadOptions& options, LoadReport* report) {
  if (!(std::isfinite(options.radius) && options.radius >= 0.0f))
    throw Error(path + ": the radius option is " + std::to_string(options.radius) +
                "; it must be finite and ≥ 0 (0 keeps a .hair file's thickness)");

  LoadReport r;
  r.format = detect_model_format(path);
  HairModel m;
  switch (r.format) {
    case ModelFormat::hair:
      m = read_hair(path);
      if (options.radius > 0.0f)
        for (Vec4f& p : m.points) p.w = options.radius;
      break;
    case ModelFormat::tfx4: m = read_tfx(path, options.radius); break;
    case ModelFormat::tfx3: m = read_tfx3(path, options.radius); break;
    case ModelFormat::tfx_text: m = read_tfx_text(path, options.radius); break;
    case ModelFormat::hairsalon: m = read_hairsalon(path, options.radius, &r.strands_skipped); break;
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
  if (report) *report = r;
  return m;
}

}  // namespace hb

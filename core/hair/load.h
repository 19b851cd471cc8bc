// One entry point from a model file to a checked HairModel: picks the reader
// by the file's content, applies the radius and densify options, rejects
// empty models.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "core/hair/hair_model.h"

namespace hb {

/// Options of load_model.
struct LoadOptions {
  /// Strand radius. Required (> 0) for the formats without widths (.tfx,
  /// TressFX 2 text, .data); for .hair a value > 0 replaces every point's
  /// radius, 0 keeps the file's thickness.
  float radius = 0;
  /// Followers per strand (densify's per_guide); 0 loads the strands as they are.
  unsigned densify = 0;
  /// Seed of densify.
  uint64_t seed = 1;
};

/// The model file formats load_model reads.
enum class ModelFormat {
  hair,       ///< Cem Yuksel's .hair: magic "HAIR" (hair_file.h)
  tfx4,       ///< TressFX 4 binary: float 4.x at byte offset 0 (tfx_file.h)
  tfx3,       ///< TressFX 3 binary: float 3.x at byte offset 0 (tfx_file.h)
  tfx_text,   ///< TressFX 2 text: a "version 2" first line (tfx_text_file.h)
  hairsalon,  ///< USC-HairSalon .data: no magic, known by its extension (hairsalon_file.h)
};

/// A short name of the format, for output ("hair", "tfx4", "tfx3", "tfx2-text", "hairsalon").
const char* model_format_name(ModelFormat f);

/// The format of the file at `path`, from its first bytes (the extension only
/// for .data, whose reader then checks every count against the file's
/// length). Throws hb::Error naming the path for a file that cannot be read,
/// an empty file, or content of no known format (listing the known ones).
ModelFormat detect_model_format(const std::string& path);

/// What load_model saw besides the model.
struct LoadReport {
  ModelFormat format = ModelFormat::hair;
  /// Strands the reader left out: a HairSalon file's one-point scalp samples.
  size_t strands_skipped = 0;
};

/// The model in `path`, in any ModelFormat. Throws hb::Error for an unknown
/// format (naming the path and the known ones), a negative or non-finite
/// radius, any reader error, or a model with no curves. Fills `report` when given.
HairModel load_model(const std::string& path, const LoadOptions& options, LoadReport* report = nullptr);

}  // namespace hb

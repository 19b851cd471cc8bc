// One entry point from a model file to a checked HairModel: picks the reader
// by extension, applies the radius and densify options, rejects empty models.
#pragma once

#include <cstdint>
#include <string>

#include "core/hair/hair_model.h"

namespace hb {

/// Options of load_model.
struct LoadOptions {
  /// Strand radius. Required (> 0) for .tfx, which has no widths; for .hair a
  /// value > 0 replaces every point's radius, 0 keeps the file's thickness.
  float radius = 0;
  /// Followers per strand (densify's per_guide); 0 loads the strands as they are.
  unsigned densify = 0;
  /// Seed of densify.
  uint64_t seed = 1;
};

/// The model in `path` (.hair or .tfx, extension case-insensitive). Throws
/// hb::Error for an unknown extension (naming the path and the known ones), a
/// negative or non-finite radius, any reader error, or a model with no curves.
HairModel load_model(const std::string& path, const LoadOptions& options);

}  // namespace hb

// AMD TressFX binary asset (.tfx), version 4 (the layout of TressFX 4's
// TressFXAsset loader; numbers little-endian):
//
//   offset  size  field
//        0     4  float  version (4.0)
//        4     4  uint32 numHairStrands
//        8     4  uint32 numVerticesPerStrand   (every strand has this many)
//       12     4  uint32 offsetVertexPosition   (byte offset of the positions)
//       16     4  uint32 offsetStrandUV
//       20     4  uint32 offsetVertexUV
//       24     4  uint32 offsetStrandThickness
//       28     4  uint32 offsetVertexColor
//       32   128  uint32 reserved[32]
//      160        data; positions are float32 × 4 per vertex, strand by strand,
//                 numHairStrands × numVerticesPerStrand of them
//
// The fourth position value is the simulation's inverse mass (0 pins a root),
// not a width, so the radius comes from the caller.
#pragma once

#include <cstddef>
#include <string>

#include "core/hair/hair_model.h"

namespace hb {

/// Size of the fixed .tfx v4 header in bytes.
inline constexpr size_t kTfxHeaderBytes = 160;

/// Reads a .tfx v4 file; every point gets `radius` (the radius option, which
/// must be positive and finite). Only the positions are read. Throws hb::Error
/// naming the file and the byte offset, strand or vertex for every malformed
/// input; sizes are checked against the file's real length before allocating.
HairModel read_tfx(const std::string& path, float radius);

}  // namespace hb

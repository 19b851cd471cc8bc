// AMD TressFX binary assets (.tfx), versions 4 and 3. Numbers little-endian;
// every strand has the same number of vertices; positions only, no widths.
//
// Version 4 (the layout of TressFX 4's TressFXAsset loader):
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
//
// Version 3 (TressFX 3.x exporters and viewer media, e.g. AMD's bear.tfx):
//
//   offset  size  field
//        0     4  float  version (3.0)
//        4     4  uint32 numHairStrands         (guide strands)
//        8     4  uint32 numVerticesPerStrand   (every strand has this many)
//       12     4  uint32 numFollowHairsPerGuideHair  (the viewer's .tfxproj sets it)
//       16     4  bool   bothEndsImmovable (1 byte, 3 padding)
//       20   124  uint32 reserved1[31]
//      144     4  uint32 verticesOffset         (byte offset of the positions)
//      148     4  uint32 perStrandThicknessOffset  (0 = absent; the other
//      152     4  uint32 perStrandTexCoordOffset    offsets likewise)
//      156     4  uint32 perVertexColorOffset
//      160     4  uint32 guideHairStrandOffset
//      164     4  uint32 perVertexTexCoordOffset
//      168   128  uint32 reserved2[32]
//      296        data; positions are float32 × 3 per vertex, strand by strand
//
// Only the positions are read; the radius comes from the caller here too.
#pragma once

#include <cstddef>
#include <string>

#include "core/hair/hair_model.h"

namespace hb {

/// Size of the fixed .tfx v4 header in bytes.
inline constexpr size_t kTfxHeaderBytes = 160;
/// Size of the fixed .tfx v3 header in bytes.
inline constexpr size_t kTfx3HeaderBytes = 296;

/// Reads a .tfx v4 file; every point gets `radius` (the radius option, which
/// must be positive and finite). Only the positions are read. Throws hb::Error
/// naming the file and the byte offset, strand or vertex for every malformed
/// input; sizes are checked against the file's real length before allocating.
HairModel read_tfx(const std::string& path, float radius);

/// Reads a .tfx v3 file (any version 3.x) as read_tfx does a v4 one.
HairModel read_tfx3(const std::string& path, float radius);

}  // namespace hb

// Cem Yuksel's .hair format (http://www.cemyuksel.com/research/hairmodels/),
// the format of the paper's wavy and curly models. Layout, little-endian:
//
//   offset  size  field
//        0     4  "HAIR"
//        4     4  uint32 hair_count
//        8     4  uint32 point_count
//       12     4  uint32 arrays: bit flags, see kHair* below
//       16     4  uint32 default_segments      (used when there is no segments array)
//       20     4  float  default_thickness     (used when there is no thickness array)
//       24     4  float  default_transparency
//       28    12  float  default_color[3]
//       40    88  char   info (free text, NUL-terminated)
//      128        the arrays whose flags are set, in flag order:
//                 segments     uint16 × hair_count   (a hair of s segments has s + 1 points)
//                 points       float32 × 3 × point_count
//                 thickness    float32 × point_count (a diameter: radius = thickness / 2)
//                 transparency float32 × point_count
//                 colors       float32 × 3 × point_count
#pragma once

#include <cstdint>
#include <string>

#include "core/hair/hair_model.h"

namespace hb {

// The .hair header's array flags (the `arrays` word).
inline constexpr uint32_t kHairSegments = 1;      ///< per-hair segment counts
inline constexpr uint32_t kHairPoints = 2;        ///< positions; required
inline constexpr uint32_t kHairThickness = 4;     ///< per-point diameters
inline constexpr uint32_t kHairTransparency = 8;  ///< per-point transparency (skipped on read)
inline constexpr uint32_t kHairColors = 16;       ///< per-point RGB (skipped on read)

/// Size of the fixed .hair header in bytes.
inline constexpr size_t kHairHeaderBytes = 128;

/// Reads a .hair file. Radii are half the thickness (per point, or the header
/// default). Transparency and colours are skipped. Throws hb::Error naming the
/// file and the byte offset, strand or point for every malformed input; sizes
/// are checked against the file's real length before anything is allocated.
HairModel read_hair(const std::string& path);

/// Writes `m` as .hair with the given arrays (kHair* bits; kHairPoints is
/// required). Without kHairSegments every strand must have the same number of
/// points; without kHairThickness every radius must be equal (it becomes the
/// default thickness). Transparency and colours, which the model lacks, are
/// written as 0 and 0.5 grey. `info` is cut to 87 bytes. Throws hb::Error for a
/// model the chosen arrays cannot represent, or when the file cannot be written.
void write_hair(const std::string& path, const HairModel& m,
                uint32_t arrays = kHairSegments | kHairPoints | kHairThickness,
                const std::string& info = "hairbench");

}  // namespace hb

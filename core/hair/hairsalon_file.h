// The USC-HairSalon hairstyle database's .data files (Hu et al. 2015, "Single-
// View Hair Modeling Using a Hairstyle Database"). No magic; little-endian:
//
//   offset  size  field
//        0     4  int32 strand_count
//        4        strand_count strands, each:
//                   int32 point_count
//                   float32 × 3 × point_count   (x y z)
//
// The file ends with the last strand. A strand of one point (or none) is a
// scalp sample that grew no hair: the reader skips it and counts it. The
// models are y-up, in metres; they carry no widths.
#pragma once

#include <cstddef>
#include <string>

#include "core/hair/hair_model.h"

namespace hb {

/// Reads a .data file; every point gets `radius` (positive and finite).
/// Strands of fewer than two points are left out and counted in `*skipped`
/// (when given). Throws hb::Error naming the file and the byte offset for a
/// negative count, a strand past the end of the file, bytes after the last
/// strand, or a non-finite coordinate; nothing is allocated before every count
/// is checked against the file's length.
HairModel read_hairsalon(const std::string& path, float radius, size_t* skipped = nullptr);

}  // namespace hb

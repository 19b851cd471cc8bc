#include "core/hair/hairsalon_file.h"

#include <cstdint>
#include <vector>

#include "core/error.h"
#include "core/hair/file_io.h"

namespace hb {

HairModel read_hairsalon(const std::string& path, float radius, size_t* skipped) {
  require_radius(path, radius, "HairSalon .data file");
  const std::vector<unsigned char> bytes = read_file_bytes(path, "HairSalon .data file");
  const uint64_t size = bytes.size();
  const unsigned char* data = bytes.data();
  if (size < 4)
    fail(path, "truncated HairSalon .data file: it has " + std::to_string(size) +
                   " bytes, the strand count at byte offset 0 needs 4");
  const int32_t strands = load_i32(data);
  if (strands < 0) fail(path, "the strand count at byte offset 0 is negative (" + std::to_string(strands) + ")");
  if (uint64_t(strands) > (size - 4) / 4)
    fail(path, "the strand count at byte offset 0 is " + std::to_string(strands) + ", but " +
                   std::to_string(size) + " bytes cannot hold that many point counts");

  // First pass: every count against the file's length, so the second pass
  // allocates exactly what the file holds.
  uint64_t at = 4, kept_points = 0, kept_strands = 0;
  for (int32_t k = 0; k < strands; ++k) {
    if (size - at < 4)
      fail(path, "the point count of strand " + std::to_string(k) + " at byte offset " + std::to_string(at) +
                     " is past the end of the file (" + std::to_string(size) + " bytes)");
    const int32_t n = load_i32(data + at);
    if (n < 0)
      fail(path, "strand " + std::to_string(k) + " has a negative point count (" + std::to_string(n) +
                     ") at byte offset " + std::to_string(at));
    if (uint64_t(n) > (size - at - 4) / 12)
      fail(path, "strand " + std::to_string(k) + " (" + std::to_string(n) + " points × 12 bytes from byte offset " +
                     std::to_string(at + 4) + ") runs past the end of the file (" + std::to_string(size) + " bytes)");
    if (n >= 2) kept_points += uint64_t(n), ++kept_strands;
    at += 4 + 12 * uint64_t(n);
  }
  if (at != size)
    fail(path, std::to_string(size - at) + " bytes follow the last strand (byte offset " + std::to_string(at) +
                   "): the counts do not describe this file");
  if (kept_points > 0xffffffffull) fail(path, "more than 2^32 − 1 points");

  HairModel m;
  m.points.reserve(kept_points);
  m.strand_begin.reserve(kept_strands + 1);
  at = 4;
  for (int32_t k = 0; k < strands; ++k) {
    const uint32_t n = uint32_t(load_i32(data + at));
    at += 4;
    for (uint32_t j = 0; j < n; ++j, at += 12) {
      const Vec3f p{load_f32(data + at), load_f32(data + at + 4), load_f32(data + at + 8)};
      if (!is_finite(p))
        fail(path, "point " + std::to_string(j) + " of strand " + std::to_string(k) +
                       " has a non-finite coordinate at byte offset " + std::to_string(at));
      if (n >= 2) m.points.push_back(Vec4f(p, radius));
    }
    if (n >= 2) m.strand_begin.push_back(uint32_t(m.points.size()));
  }
  if (skipped) *skipped = size_t(strands) - size_t(kept_strands);
  return m;
}

}  // namespace hb

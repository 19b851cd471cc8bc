#include "core/hair/tfx_file.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <vector>

#include "core/error.h"

namespace hb {
namespace {

// Explicit little-endian loads (hair_file.cpp has the same helpers).
uint32_t load_u32(const unsigned char* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}
float load_f32(const unsigned char* p) { return std::bit_cast<float>(load_u32(p)); }

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw Error(path + ": " + what);
}

}  // namespace

HairModel read_tfx(const std::string& path, float radius) {
  if (!(std::isfinite(radius) && radius > 0.0f))
    fail(path, "the radius option is " + std::to_string(radius) +
                   "; a .tfx file carries no widths, so a positive, finite radius is required");

  // Only the header is read first; the positions are read once their extent
  // is known to lie inside the file.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail(path, "is a directory, not a .tfx file");
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) fail(path, "cannot open .tfx file for reading");
  const std::streamoff length = in.tellg();
  if (length < 0) fail(path, "cannot determine the file length");
  const uint64_t size = uint64_t(length);
  if (size < kTfxHeaderBytes)
    fail(path, "truncated .tfx header: the file has " + std::to_string(size) +
                   " bytes, the header needs " + std::to_string(kTfxHeaderBytes));
  unsigned char header[kTfxHeaderBytes];
  in.seekg(0);
  in.read(reinterpret_cast<char*>(header), sizeof(header));
  if (in.gcount() != std::streamsize(sizeof(header))) fail(path, "read error in the header");

  const float version = load_f32(header + 0);
  const uint32_t strands = load_u32(header + 4);
  const uint32_t per_strand = load_u32(header + 8);
  const uint32_t offset = load_u32(header + 12);
  // Version 3 files have another header; accept any 4.x (the exporter writes 4.0).
  if (!(version >= 4.0f && version < 5.0f))
    fail(path, "unsupported .tfx version " + std::to_string(version) +
                   " at byte offset 0 (this reader knows version 4)");
  if (strands > 0 && per_strand == 0)
    fail(path, "numVerticesPerStrand (byte offset 8) is 0 for " + std::to_string(strands) + " strands");
  if (offset < kTfxHeaderBytes)
    fail(path, "offsetVertexPosition (byte offset 12) is " + std::to_string(offset) +
                   ", inside the 160-byte header");
  // (2^32 − 1)² vertices × 16 bytes would overflow 64 bits: compare counts.
  const uint64_t vertices = uint64_t(strands) * per_strand;
  if (offset > size || vertices > (size - offset) / 16)
    fail(path, "the positions (" + std::to_string(strands) + " strands × " + std::to_string(per_strand) +
                   " vertices × 16 bytes from byte offset " + std::to_string(offset) +
                   ") run past the end of the file (" + std::to_string(size) + " bytes)");
  // vertices ≤ size / 16 now, so it fits the model's 32-bit point indices for
  // any file below 64 GiB; say so rather than wrap.
  if (vertices > 0xffffffffull) fail(path, "more than 2^32 − 1 vertices");
  const uint64_t bytes_needed = 16 * vertices;

  std::vector<unsigned char> data(bytes_needed);
  in.seekg(std::streamoff(offset));
  in.read(reinterpret_cast<char*>(data.data()), std::streamsize(bytes_needed));
  if (uint64_t(in.gcount()) != bytes_needed) fail(path, "read error in the positions");

  HairModel m;
  m.points.resize(vertices);
  m.strand_begin.resize(size_t(strands) + 1);
  for (uint32_t k = 0; k < strands; ++k) {
    m.strand_begin[k] = k * per_strand;
    for (uint32_t j = 0; j < per_strand; ++j) {
      const uint64_t v = uint64_t(k) * per_strand + j;
      const unsigned char* p = data.data() + 16 * v;
      Vec3f pos{load_f32(p), load_f32(p + 4), load_f32(p + 8)};
      if (!is_finite(pos))
        fail(path, "vertex " + std::to_string(j) + " of strand " + std::to_string(k) +
                       " has a non-finite coordinate at byte offset " + std::to_string(offset + 16 * v));
      m.points[v] = Vec4f(pos, radius);
    }
  }
  m.strand_begin[strands] = uint32_t(vertices);
  return m;
}

}  // namespace hb

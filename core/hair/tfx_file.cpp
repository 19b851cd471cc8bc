#include "core/hair/tfx_file.h"

#include <cstdint>
#include <vector>

#include "core/error.h"
#include "core/hair/file_io.h"

namespace hb {
namespace {

/// Where one .tfx version keeps what the reader needs.
struct TfxLayout {
  int version;             ///< the major version this layout belongs to
  size_t header_bytes;     ///< 160 (v4) or 296 (v3)
  size_t offset_field;     ///< byte offset of the positions' offset word
  const char* offset_name; ///< that word's name in AMD's header struct
  unsigned stride;         ///< bytes per vertex: float4 (v4) or float3 (v3)
};

constexpr TfxLayout kTfx4{4, kTfxHeaderBytes, 12, "offsetVertexPosition", 16};
constexpr TfxLayout kTfx3{3, kTfx3HeaderBytes, 144, "verticesOffset", 12};

// Both versions keep the version at 0, the strand count at 4 and the vertices
// per strand at 8; they differ in the header size, where the positions' offset
// is kept, and the vertex stride.
HairModel read_tfx_version(const std::string& path, float radius, const TfxLayout& l) {
  require_radius(path, radius, ".tfx file");
  const std::vector<unsigned char> bytes = read_file_bytes(path, ".tfx file");
  const uint64_t size = bytes.size();
  if (size < l.header_bytes)
    fail(path, "truncated .tfx header: the file has " + std::to_string(size) + " bytes, the version " +
                   std::to_string(l.version) + " header needs " + std::to_string(l.header_bytes));
  const unsigned char* header = bytes.data();
  const float version = load_f32(header + 0);
  const uint32_t strands = load_u32(header + 4);
  const uint32_t per_strand = load_u32(header + 8);
  const uint32_t offset = load_u32(header + l.offset_field);
  // Any minor version is accepted (the exporters write x.0).
  if (!(version >= float(l.version) && version < float(l.version + 1)))
    fail(path, "unsupported .tfx version " + std::to_string(version) + " at byte offset 0 (this reader knows version " +
                   std::to_string(l.version) + ")");
  if (strands > 0 && per_strand == 0)
    fail(path, "numVerticesPerStrand (byte offset 8) is 0 for " + std::to_string(strands) + " strands");
  if (offset < l.header_bytes)
    fail(path, std::string(l.offset_name) + " (byte offset " + std::to_string(l.offset_field) + ") is " +
                   std::to_string(offset) + ", inside the " + std::to_string(l.header_bytes) + "-byte header");
  // (2^32 − 1)² vertices × 16 bytes would overflow 64 bits: compare counts.
  const uint64_t vertices = uint64_t(strands) * per_strand;
  if (offset > size || vertices > (size - offset) / l.stride)
    fail(path, "the positions (" + std::to_string(strands) + " strands × " + std::to_string(per_strand) +
                   " vertices × " + std::to_string(l.stride) + " bytes from byte offset " + std::to_string(offset) +
                   ") run past the end of the file (" + std::to_string(size) + " bytes)");
  // vertices ≤ size / 12 now, so it fits the model's 32-bit point indices for
  // any file below 48 GiB; say so rather than wrap.
  if (vertices > 0xffffffffull) fail(path, "more than 2^32 − 1 vertices");

  HairModel m;
  m.points.resize(vertices);
  m.strand_begin.resize(size_t(strands) + 1);
  for (uint32_t k = 0; k < strands; ++k) {
    m.strand_begin[k] = k * per_strand;
    for (uint32_t j = 0; j < per_strand; ++j) {
      const uint64_t v = uint64_t(k) * per_strand + j;
      const uint64_t at = offset + l.stride * v;
      const unsigned char* p = bytes.data() + at;
      Vec3f pos{load_f32(p), load_f32(p + 4), load_f32(p + 8)};
      if (!is_finite(pos))
        fail(path, "vertex " + std::to_string(j) + " of strand " + std::to_string(k) +
                       " has a non-finite coordinate at byte offset " + std::to_string(at));
      m.points[v] = Vec4f(pos, radius);
    }
  }
  m.strand_begin[strands] = uint32_t(vertices);
  return m;
}

}  // namespace

HairModel read_tfx(const std::string& path, float radius) { return read_tfx_version(path, radius, kTfx4); }

HairModel read_tfx3(const std::string& path, float radius) { return read_tfx_version(path, radius, kTfx3); }

}  // namespace hb

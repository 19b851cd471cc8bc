#include "core/hair/hair_file.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <vector>

#include "core/error.h"
#include "core/hair/file_io.h"

namespace hb {

HairModel read_hair(const std::string& path) {
  const std::vector<unsigned char> bytes = read_file_bytes(path, ".hair file");
  const uint64_t size = bytes.size();
  const unsigned char* data = bytes.data();

  // Header
  if (size < kHairHeaderBytes)
    fail(path, "truncated .hair header: the file has " + std::to_string(size) +
                   " bytes, the header needs " + std::to_string(kHairHeaderBytes));
  if (std::memcmp(data, "HAIR", 4) != 0)
    fail(path, "not a .hair file: wrong magic at byte offset 0 (expected \"HAIR\")");
  const uint32_t hair_count = load_u32(data + 4);
  const uint32_t point_count = load_u32(data + 8);
  const uint32_t arrays = load_u32(data + 12);
  const uint32_t default_segments = load_u32(data + 16);
  const float default_thickness = load_f32(data + 20);
  if (!(arrays & kHairPoints))
    fail(path, "the arrays field (byte offset 12, value " + std::to_string(arrays) +
                   ") has no points array (flag 2); positions are required");

  // Array extents, checked against the file length before anything is
  // allocated: a header claiming 4 billion points must fail here, not in new.
  uint64_t offset = kHairHeaderBytes;
  auto place = [&](uint32_t flag, const char* name, uint64_t bytes_needed) {
    const uint64_t begin = offset;
    if (!(arrays & flag)) return begin;
    if (bytes_needed > size - offset)
      fail(path, std::string("the ") + name + " array (" + std::to_string(bytes_needed) +
                     " bytes from byte offset " + std::to_string(offset) +
                     ") runs past the end of the file (" + std::to_string(size) + " bytes)");
    offset += bytes_needed;
    return begin;
  };
  // Byte offsets of the arrays, in flag order.
  const uint64_t seg = place(kHairSegments, "segments", 2ull * hair_count);
  const uint64_t pts = place(kHairPoints, "points", 12ull * point_count);
  const uint64_t thick = place(kHairThickness, "thickness", 4ull * point_count);
  place(kHairTransparency, "transparency", 4ull * point_count);
  place(kHairColors, "colors", 12ull * point_count);
  // Anything after the last array is ignored: some exporters pad files.

  // Strand sizes must add up to point_count exactly.
  uint64_t total = 0;
  if (arrays & kHairSegments) {
    for (uint32_t k = 0; k < hair_count; ++k) total += uint64_t(load_u16(data + seg + 2 * k)) + 1;
  } else {
    total = uint64_t(hair_count) * (uint64_t(default_segments) + 1);
  }
  if (total != point_count)
    fail(path, "the strands hold " + std::to_string(total) + " points (sum of segments + 1 over " +
                   std::to_string(hair_count) + " hairs" +
                   ((arrays & kHairSegments) ? std::string()
                                             : ", default_segments " + std::to_string(default_segments)) +
                   ") but the header's point_count (byte offset 8) is " + std::to_string(point_count));
  if (!(arrays & kHairThickness) && point_count > 0 &&
      !(std::isfinite(default_thickness) && 0.5f * default_thickness > 0.0f))
    fail(path, "default_thickness (byte offset 20) is " + std::to_string(default_thickness) +
                   " and there is no thickness array; it must be positive and finite");

  // Both sizes are now bounded by the file length.
  HairModel m;
  m.points.resize(point_count);
  m.strand_begin.resize(size_t(hair_count) + 1);
  uint32_t next = 0;
  for (uint32_t k = 0; k < hair_count; ++k) {
    uint32_t n = (arrays & kHairSegments) ? uint32_t(load_u16(data + seg + 2 * k)) + 1
                                          : default_segments + 1;
    m.strand_begin[k] = next;
    for (uint32_t i = next; i < next + n; ++i) {
      const uint64_t at = pts + 12ull * i;
      Vec3f p{load_f32(data + at), load_f32(data + at + 4), load_f32(data + at + 8)};
      if (!is_finite(p))
        fail(path, "point " + std::to_string(i) + " (strand " + std::to_string(k) +
                       ") has a non-finite coordinate at byte offset " + std::to_string(at));
      float thickness = default_thickness;
      if (arrays & kHairThickness) {
        const uint64_t t_at = thick + 4ull * i;
        thickness = load_f32(data + t_at);
        // Checked after halving, so a denormal thickness cannot become radius 0.
        if (!(std::isfinite(thickness) && 0.5f * thickness > 0.0f))
          fail(path, "thickness " + std::to_string(thickness) + " of point " + std::to_string(i) +
                         " (strand " + std::to_string(k) + ") at byte offset " + std::to_string(t_at) +
                         " must be positive and finite");
      }
      m.points[i] = Vec4f(p, 0.5f * thickness);  // thickness is a diameter
    }
    next += n;
  }
  m.strand_begin[hair_count] = next;
  return m;
}

void write_hair(const std::string& path, const HairModel& m, uint32_t arrays, const std::string& info) {
  auto bad = [&](const std::string& what) { fail(path, "cannot write .hair: " + what); };
  if (arrays & ~(kHairSegments | kHairPoints | kHairThickness | kHairTransparency | kHairColors))
    bad("unknown array flags " + std::to_string(arrays) + " (known: 1, 2, 4, 8, 16)");
  if (!(arrays & kHairPoints)) bad("the points array (flag 2) is required");
  if (m.strand_begin.empty() || m.strand_begin.front() != 0 || m.strand_begin.back() != m.points.size())
    bad("malformed model: strand_begin must start at 0 and end at points.size()");

  const size_t strands = m.strand_count();
  uint32_t default_segments = 0;
  for (size_t k = 0; k < strands; ++k) {
    if (m.strand_begin[k + 1] <= m.strand_begin[k])
      bad("strand " + std::to_string(k) + " has no points (a .hair hair has at least one)");
    const size_t segments = m.strand_size(k) - 1;
    if (arrays & kHairSegments) {
      if (segments > 0xffff)
        bad("strand " + std::to_string(k) + " has " + std::to_string(segments) +
            " segments; the segments array holds at most 65535");
    } else if (k == 0) {
      default_segments = uint32_t(segments);
    } else if (segments != default_segments) {
      bad("strand " + std::to_string(k) + " has " + std::to_string(segments) +
          " segments but strand 0 has " + std::to_string(default_segments) +
          "; without a segments array (flag 1) all strands must have the same size");
    }
  }
  // Refuse what read_hair would refuse, so every written file reads back.
  for (size_t k = 0; k < strands; ++k) {
    for (uint32_t i = m.strand_begin[k]; i < m.strand_begin[k + 1]; ++i) {
      const Vec4f& p = m.points[i];
      if (!is_finite(p.xyz()))
        bad("point " + std::to_string(i) + " (strand " + std::to_string(k) + ") is not finite");
      if (!(p.w > 0.0f && std::isfinite(2.0f * p.w)))
        bad("radius " + std::to_string(p.w) + " of point " + std::to_string(i) + " (strand " +
            std::to_string(k) + ") must be positive and finite");
      if (!(arrays & kHairThickness) && p.w != m.points[0].w)
        bad("radius of point " + std::to_string(i) + " (strand " + std::to_string(k) +
            ") differs from point 0; without a thickness array (flag 4) all radii must be equal");
    }
  }
  // With no points the default thickness is never used; 1 keeps it valid.
  const float default_thickness = m.points.empty() ? 1.0f : 2.0f * m.points[0].w;
  const uint32_t point_count = uint32_t(m.points.size());

  std::vector<unsigned char> out;
  out.reserve(kHairHeaderBytes + ((arrays & kHairSegments) ? 2 * strands : 0) + 32 * m.points.size());
  out.insert(out.end(), {'H', 'A', 'I', 'R'});
  put_u32(out, uint32_t(strands));
  put_u32(out, point_count);
  put_u32(out, arrays);
  put_u32(out, default_segments);
  put_f32(out, default_thickness);
  put_f32(out, 0.0f);  // default transparency: opaque
  for (int c = 0; c < 3; ++c) put_f32(out, 0.5f);  // default colour: grey
  char text[88] = {};
  std::memcpy(text, info.data(), std::min(info.size(), sizeof(text) - 1));
  out.insert(out.end(), text, text + sizeof(text));

  if (arrays & kHairSegments)
    for (size_t k = 0; k < strands; ++k) put_u16(out, uint16_t(m.strand_size(k) - 1));
  for (const Vec4f& p : m.points) {
    put_f32(out, p.x);
    put_f32(out, p.y);
    put_f32(out, p.z);
  }
  if (arrays & kHairThickness)
    for (const Vec4f& p : m.points) put_f32(out, 2.0f * p.w);
  if (arrays & kHairTransparency)
    for (size_t i = 0; i < m.points.size(); ++i) put_f32(out, 0.0f);
  if (arrays & kHairColors)
    for (size_t i = 0; i < 3 * m.points.size(); ++i) put_f32(out, 0.5f);

  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) fail(path, "cannot open .hair file for writing");
  f.write(reinterpret_cast<const char*>(out.data()), std::streamsize(out.size()));
  f.close();
  if (!f) fail(path, "write error");
}

}  // namespace hb

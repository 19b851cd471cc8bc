// What the model readers and writers share: little-endian loads and stores,
// assembled byte by byte so that no format depends on the host's byte order;
// whole-file reads, whose length bounds every later allocation; the check of
// the radius option of the formats that carry no widths.
#pragma once

#include <bit>
#include <cstdint>
#include <string>
#include <vector>

namespace hb {

inline uint32_t load_u32(const unsigned char* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}
inline uint16_t load_u16(const unsigned char* p) { return uint16_t(p[0] | p[1] << 8); }
inline int32_t load_i32(const unsigned char* p) { return std::bit_cast<int32_t>(load_u32(p)); }
inline float load_f32(const unsigned char* p) { return std::bit_cast<float>(load_u32(p)); }

inline void put_u32(std::vector<unsigned char>& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(uint8_t(v >> (8 * i)));
}
inline void put_u16(std::vector<unsigned char>& out, uint16_t v) {
  out.push_back(uint8_t(v));
  out.push_back(uint8_t(v >> 8));
}
inline void put_f32(std::vector<unsigned char>& out, float v) { put_u32(out, std::bit_cast<uint32_t>(v)); }

/// The path's extension in lower case, with its dot (".hair"), or "".
std::string lower_extension(const std::string& path);

/// Throws hb::Error "path: what".
[[noreturn]] void fail(const std::string& path, const std::string& what);

/// The whole file at `path`. `kind` names the format in the messages (".hair
/// file"). Throws hb::Error for a directory, a file that cannot be opened or
/// a read error.
std::vector<unsigned char> read_file_bytes(const std::string& path, const std::string& kind);

/// Throws hb::Error naming the file unless `radius` is positive and finite:
/// `kind` (".tfx file") carries no widths, so the caller's radius is all there is.
void require_radius(const std::string& path, float radius, const std::string& kind);

}  // namespace hb

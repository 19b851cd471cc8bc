#include "core/hair/file_io.h"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.h"

namespace hb {

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

void fail(const std::string& path, const std::string& what) { throw Error(path + ": " + what); }

std::vector<unsigned char> read_file_bytes(const std::string& path, const std::string& kind) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail(path, "is a directory, not a " + kind);
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) fail(path, "cannot open " + kind + " for reading");
  const std::streamoff length = in.tellg();
  if (length < 0) fail(path, "cannot determine the file length");
  std::vector<unsigned char> bytes(static_cast<size_t>(length));
  in.seekg(0);
  in.read(reinterpret_cast<char*>(bytes.data()), length);
  if (in.gcount() != length) fail(path, "read error");
  return bytes;
}

void require_radius(const std::string& path, float radius, const std::string& kind) {
  if (!(std::isfinite(radius) && radius > 0.0f))
    fail(path, "the radius option is " + std::to_string(radius) + "; a " + kind +
                   " carries no widths, so a positive, finite radius is required");
}

}  // namespace hb

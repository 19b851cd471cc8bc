// What the fuzz targets share: the readers take paths, so each input is
// written to one temporary file per process first.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "core/error.h"
#include "core/hair/load.h"

namespace hb::fuzz {

/// Writes the input to this process's temp file (with the extension the
/// reader dispatches on) and returns its path.
inline std::string as_file(const uint8_t* data, size_t size, const char* ext) {
  static const std::string path = "/tmp/hairbench-fuzz-" + std::to_string(::getpid()) + ext;
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) __builtin_trap();
  if (size) std::fwrite(data, 1, size, f);
  std::fclose(f);
  return path;
}

/// What each model target does: the input, as a file with extension `ext`,
/// loads into a model whose curves are made, or is refused with one hb::Error.
inline int load_or_refuse(const uint8_t* data, size_t size, const char* ext, const LoadOptions& options) {
  std::string path = as_file(data, size, ext);
  try {
    HairModel m = load_model(path, options);
    (void)catmull_rom_curves(m);
  } catch (const Error&) {
  }
  return 0;
}

}  // namespace hb::fuzz

// Helpers of the file-format tests: temporary files, byte patching and the
// messages of refused files.
#pragma once

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"

#if defined(__linux__)
#include <unistd.h>
#endif

#ifndef HB_SHARED_DIR
#define HB_SHARED_DIR "/work/shared"
#endif

namespace hb::test {

/// The shared real models the tests read (../shared/data; see its README).
inline const std::string kBear = HB_SHARED_DIR "/data/tressfx-bear/bear.tfx";
inline const std::string kRatboy = HB_SHARED_DIR "/data/tressfx-ratboy/Ratboy_mohawk.tfx";

/// A unique path under the temp directory, removed when the test ends.
struct TempFile {
  std::filesystem::path path;
  explicit TempFile(const std::string& ext) {
    static unsigned counter = 0;
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string("hb_") + (info ? info->name() : "test") + "_" +
#if defined(__linux__)
                       std::to_string(::getpid()) + "_" +
#endif
                       std::to_string(counter++) + ext;
    path = std::filesystem::temp_directory_path() / name;
  }
  ~TempFile() {
    std::error_code ec;
    std::filesystem::remove(path, ec);
  }
  std::string str() const { return path.string(); }
};

/// A unique folder path under the temp directory (not created), removed with
/// everything in it when the test ends.
struct TempDir : TempFile {
  TempDir() : TempFile(".d") {}
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

inline std::vector<unsigned char> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
inline void write_bytes(const std::string& path, const std::vector<unsigned char>& b) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
}
inline void patch_u32(std::vector<unsigned char>& b, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = uint8_t(v >> (8 * i));
}
inline void patch_f32(std::vector<unsigned char>& b, size_t at, float v) {
  patch_u32(b, at, std::bit_cast<uint32_t>(v));
}

/// Runs f and returns the hb::Error message; fails the test if f does not throw one.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected hb::Error, got another exception: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected hb::Error, nothing was thrown";
  return {};
}

}  // namespace hb::test

/// Expects the message `text` to contain `part`, and prints it if not.
#define EXPECT_CONTAINS(text, part) \
  EXPECT_NE(std::string(text).find(part), std::string::npos) << "message: " << (text)

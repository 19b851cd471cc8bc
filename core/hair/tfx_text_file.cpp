#include "core/hair/tfx_text_file.h"

#include <charconv>
#include <cmath>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "core/hair/file_io.h"

namespace hb {
namespace {

/// The words of a line; commas separate like blanks, so "1, 2, 3" and "1 2 3" read alike.
std::vector<std::string_view> words_of(std::string_view line) {
  std::vector<std::string_view> words;
  size_t i = 0;
  auto separator = [](char c) { return c == ' ' || c == '\t' || c == ',' || c == '\r'; };
  while (i < line.size()) {
    while (i < line.size() && separator(line[i])) ++i;
    size_t j = i;
    while (j < line.size() && !separator(line[j])) ++j;
    if (j > i) words.push_back(line.substr(i, j - i));
    i = j;
  }
  return words;
}

/// One line and its 1-based number, for messages.
struct Line {
  size_t number;
  std::vector<std::string_view> words;
};

template <class T>
bool parse_number(std::string_view s, T& out) {
  const char* end = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(s.data(), end, out);
  return ec == std::errc() && ptr == end;
}

std::string quoted(const std::vector<std::string_view>& words) {
  std::string s;
  for (std::string_view w : words) {
    if (!s.empty()) s += ' ';
    s += w;
  }
  return "\"" + s + "\"";
}

}  // namespace

bool looks_like_tfx_text(const std::string& text) {
  const size_t begin = text.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return false;
  const std::string_view rest = std::string_view(text).substr(begin);
  if (!rest.starts_with("version")) return false;
  const size_t digit = rest.find_first_not_of(" \t", 7);
  return digit > 7 && digit < rest.size() && rest[digit] == '2';
}

HairModel read_tfx_text(const std::string& path, float radius) {
  require_radius(path, radius, "TressFX 2 text file");
  const std::vector<unsigned char> bytes = read_file_bytes(path, "TressFX 2 text file");
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());

  // Non-blank lines only; the file's size bounds their number.
  std::vector<Line> lines;
  size_t number = 0;
  for (size_t at = 0; at <= text.size();) {
    size_t end = text.find('\n', at);
    if (end == std::string_view::npos) end = text.size();
    ++number;
    std::vector<std::string_view> words = words_of(text.substr(at, end - at));
    if (!words.empty()) lines.push_back({number, std::move(words)});
    at = end + 1;
  }
  auto bad = [&](const Line& l, const std::string& what) {
    fail(path, "line " + std::to_string(l.number) + ": " + what);
  };

  if (lines.empty()) fail(path, "empty TressFX 2 text file (no \"version 2.x\" line)");
  float version = 0;
  if (lines[0].words.size() != 2 || lines[0].words[0] != "version" || !parse_number(lines[0].words[1], version))
    bad(lines[0], "expected \"version 2.x\", found " + quoted(lines[0].words));
  if (!(version >= 2.0f && version < 3.0f))
    bad(lines[0], "unsupported TressFX text version " + std::string(lines[0].words[1]) + " (this reader knows 2.x)");

  // Header: everything before the first strand line.
  size_t i = 1;
  long long declared_strands = -1;
  const Line* declared_at = nullptr;
  for (; i < lines.size() && lines[i].words[0] != "strand"; ++i) {
    const Line& l = lines[i];
    const std::string_view key = l.words[0];
    if (key == "scale" || key == "rotation" || key == "translation") {
      const float identity = key == "scale" ? 1.0f : 0.0f;
      const size_t want = key == "scale" ? 1 : 3;
      bool ok = l.words.size() == want + 1;
      for (size_t w = 1; ok && w < l.words.size(); ++w) {
        float v = 0;
        ok = parse_number(l.words[w], v) && v == identity;
      }
      if (!ok)
        bad(l, quoted(l.words) + " is not the identity; this reader applies no transform (expected " +
                   std::string(key) + (key == "scale" ? " 1" : " 0 0 0") + ")");
    } else if (key == "numStrands") {
      if (l.words.size() != 2 || !parse_number(l.words[1], declared_strands) || declared_strands < 0)
        bad(l, "expected \"numStrands N\" with N ≥ 0, found " + quoted(l.words));
      declared_at = &l;
    }
  }

  HairModel m;
  while (i < lines.size()) {
    const Line& l = lines[i++];
    const std::vector<std::string_view>& w = l.words;
    long long index = -1, n = -1;
    if (w[0] != "strand" || w.size() < 4 || w[2] != "numVerts" || !parse_number(w[1], index) ||
        !parse_number(w[3], n))
      bad(l, "expected \"strand I numVerts N …\", found " + quoted(w));
    if (index != (long long)m.strand_count())
      bad(l, "strand " + std::string(w[1]) + " where strand " + std::to_string(m.strand_count()) +
                 " was expected (strands are numbered from 0 in file order)");
    if (n < 1) bad(l, "strand " + std::to_string(index) + " has numVerts " + std::string(w[3]) + "; at least 1");
    // Before any allocation: the vertex lines must be in the file.
    if (uint64_t(n) > lines.size() - i)
      bad(l, "strand " + std::to_string(index) + " announces " + std::to_string(n) + " vertices but only " +
                 std::to_string(lines.size() - i) + " lines follow");
    if (m.points.size() + uint64_t(n) > 0xffffffffull) bad(l, "more than 2^32 − 1 vertices");
    for (long long j = 0; j < n; ++j) {
      const Line& v = lines[i++];
      Vec3f p;
      if (v.words.size() != 3 || !parse_number(v.words[0], p.x) || !parse_number(v.words[1], p.y) ||
          !parse_number(v.words[2], p.z))
        bad(v, "vertex " + std::to_string(j) + " of strand " + std::to_string(index) +
                   ": expected three numbers \"x, y, z\", found " + quoted(v.words));
      if (!is_finite(p))
        bad(v, "vertex " + std::to_string(j) + " of strand " + std::to_string(index) + " is not finite");
      m.points.push_back(Vec4f(p, radius));
    }
    m.strand_begin.push_back(uint32_t(m.points.size()));
  }
  if (declared_at && uint64_t(declared_strands) != m.strand_count())
    bad(*declared_at, "numStrands is " + std::to_string(declared_strands) + " but the file holds " +
                          std::to_string(m.strand_count()) + " strands");
  return m;
}

}  // namespace hb

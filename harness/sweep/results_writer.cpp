#include "harness/sweep/results_writer.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/error.h"

namespace hb {

const std::vector<std::string>& result_columns() {
  static const std::vector<std::string> cols = {
      "model", "style", "curves", "segments", "variant", "base_variant", "theta", "segments_per_curve", "fit_memory_of", "ray_kind", "rays", "threads",
      "rep", "seconds", "traces", "mrps", "paired_variant", "paired_mrps", "build_s", "prim_gen_s", "compress_s", "build_threads", "build_peak_mem",
      "mem_aabb", "mem_quant", "mem_obb", "mem_leaf", "mem_curves", "mem_bvh", "mem_total",
      "nodes_aabb", "nodes_quant", "nodes_obb", "leaves", "depth",
      "visits_aabb", "visits_quant", "visits_obb", "visits_leaf", "segment_tests", "segment_loads", "piece_tests",
      "hits", "hit_rate", "agree_rate", "agree_exact", "bvh_hash", "levels", "leaf_size", "seed", "options", "host"};
  return cols;
}

namespace {
/// Columns added after results.csv files were first kept: an older file may lack
/// them, and its rows read as this (a pass was then one trace).
const std::map<std::string, std::string> kLaterColumns = {
    {"segments_per_curve", ""}, {"fit_memory_of", ""}, {"traces", "1"}};

size_t column_index(std::string_view column) {
  const auto& cols = result_columns();
  for (size_t i = 0; i < cols.size(); ++i)
    if (cols[i] == column) return i;
  throw std::logic_error("no results column " + std::string(column));
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

/// Splits one CSV record (RFC 4180 quoting, no newlines inside fields).
std::vector<std::string> csv_split(const std::string& line, const std::string& where) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') out.back() += '"', ++i;
      else if (c == '"') quoted = false;
      else out.back() += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  if (quoted) throw Error(where + ": unterminated quoted field");
  return out;
}
}  // namespace

ResultRow::ResultRow() : cells_(result_columns().size()) {}
void ResultRow::set(std::string_view column, std::string value) { cells_[column_index(column)] = std::move(value); }
void ResultRow::set(std::string_view column, double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", value);
  set(column, std::string(buf));
}
void ResultRow::set(std::string_view column, uint64_t value) { set(column, std::to_string(value)); }
const std::string& ResultRow::get(std::string_view column) const { return cells_[column_index(column)]; }

std::string build_key(std::string_view model, std::string_view variant, std::string_view theta) {
  return std::string(model) + "|" + std::string(variant) + "|" + std::string(theta);
}
std::string build_key(const ResultRow& r) {
  return build_key(r.get("model"), r.get("variant"), build_target(r.get("theta"), r.get("segments_per_curve"), r.get("fit_memory_of")));
}

std::string build_target(std::string_view theta, std::string_view segments_per_curve, std::string_view fit_memory_of) {
  if (!fit_memory_of.empty()) return "fit_memory_of=" + std::string(fit_memory_of);
  if (!segments_per_curve.empty()) return "segments_per_curve=" + std::string(segments_per_curve);
  return std::string(theta);
}

std::string number_text(double x) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, end);
}

std::string theta_text(float theta) {
  if (!std::isfinite(theta)) return "";
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, theta);
  return std::string(buf, end);
}

void write_file_atomically(const std::string& path, const std::string& text) {
  std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(tmp + ": cannot open for writing");
    out << text;
    out.flush();
    if (!out) throw Error(tmp + ": write error (disk full?)");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw Error(path + ": cannot replace it with " + tmp + ": " + ec.message());
}

std::vector<ResultRow> read_results(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open");
  std::string line;
  if (!std::getline(in, line)) throw Error(path + ": empty file, expected a results.csv header");
  // Files from before the columns that came later lack them: their cells read as kLaterColumns says.
  const std::vector<std::string> header = csv_split(line, path + ":1");
  std::vector<std::string> expected;
  std::vector<std::pair<std::string, std::string>> absent;
  for (const std::string& c : result_columns()) {
    if (std::find(header.begin(), header.end(), c) != header.end() || !kLaterColumns.count(c)) expected.push_back(c);
    else absent.emplace_back(c, kLaterColumns.at(c));
  }
  if (header != expected)
    throw Error(path + ":1: the header is not this hairbench's results columns (written by another version?)");
  std::vector<ResultRow> rows;
  for (size_t n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    std::vector<std::string> cells = csv_split(line, path + ":" + std::to_string(n));
    if (cells.size() != header.size())
      throw Error(path + ":" + std::to_string(n) + ": " + std::to_string(cells.size()) + " fields, expected " +
                  std::to_string(header.size()));
    ResultRow r;
    for (size_t i = 0; i < header.size(); ++i) r.set(header[i], std::move(cells[i]));
    for (const auto& [column, value] : absent) r.set(column, value);
    rows.push_back(std::move(r));
  }
  return rows;
}

void write_results(const std::string& path, const std::vector<ResultRow>& rows) {
  std::ostringstream out;
  auto record = [&](const std::vector<std::string>& cells) {
    for (size_t i = 0; i < cells.size(); ++i) out << (i ? "," : "") << csv_field(cells[i]);
    out << "\n";
  };
  record(result_columns());
  for (const ResultRow& r : rows) record(r.cells());
  write_file_atomically(path, out.str());
}

void ResultsFile::load() { rows_ = read_results(path_); }

void ResultsFile::append(const std::vector<ResultRow>& rows) {
  rows_.insert(rows_.end(), rows.begin(), rows.end());
  write_results(path_, rows_);
}

}  // namespace hb

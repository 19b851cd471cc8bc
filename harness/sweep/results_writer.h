// results.csv: the sweep's tidy table, one row per model × variant × θ × ray
// kind × threads × repetition, with the columns below (docs/sweeps.md).
// Rows are kept in memory and the whole file is rewritten through a
// temporary and a rename after every finished build, so a killed sweep leaves
// the last complete table, never a torn row.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace hb {

/// The columns, in file order.
const std::vector<std::string>& result_columns();

/// One row: a value per column, empty where a variant has no such figure.
class ResultRow {
 public:
  ResultRow();
  void set(std::string_view column, std::string value);
  void set(std::string_view column, double value);  ///< %.9g
  void set(std::string_view column, uint64_t value);
  const std::string& get(std::string_view column) const;
  const std::vector<std::string>& cells() const { return cells_; }
  std::vector<std::string>& cells() { return cells_; }

 private:
  std::vector<std::string> cells_;
};

/// Identifies one build in the sweep: the rows it produced share it. A build
/// whose θ was found (for segments per curve, or to fit a memory budget) is
/// known by that target, not by the θ it found.
std::string build_key(const ResultRow& r);
std::string build_key(std::string_view model, std::string_view variant, std::string_view theta);
/// build_key's last part: the θ text, or the target its θ was found for.
std::string build_target(std::string_view theta, std::string_view segments_per_curve, std::string_view fit_memory_of);

/// Shortest text that reads back the same double (a segments_per_curve cell).
std::string number_text(double x);

/// Text of a θ in results: shortest form that reads back the same float; empty for B.
std::string theta_text(float theta);

class ResultsFile {
 public:
  explicit ResultsFile(std::string path) : path_(std::move(path)) {}
  /// Reads an existing results.csv (its header must be result_columns()).
  void load();
  void append(const std::vector<ResultRow>& rows);  ///< and rewrite the file atomically
  const std::vector<ResultRow>& rows() const { return rows_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::vector<ResultRow> rows_;
};

/// Reads any results.csv, also one written before segments_per_curve and
/// fit_memory_of were columns (their cells read empty); an hb::Error naming
/// the file and line on a malformed one.
std::vector<ResultRow> read_results(const std::string& path);
/// Writes rows as results.csv through path.tmp and a rename.
void write_results(const std::string& path, const std::vector<ResultRow>& rows);

/// Writes text to path through path.tmp and a rename.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace hb

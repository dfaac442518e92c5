#pragma once
/// @file demo_log.hpp
/// @brief The CSV files gaitcast-demo-logger writes with --log-dir (a header row, then one row
/// per received sample), read for `gaitcast demo-summary`. No DDS.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace gaitcast::demo {

/// Missing or inconsistent demo input; the message names the file and, for a cell, its line.
class DemoInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A CSV table with a header row; cells kept as text and converted on access, so an unused
/// column never fails and a bad cell is reported with its line and column name.
class CsvTable {
 public:
  CsvTable() = default;
  /// Parses `text` (named `name` in errors). Throws DemoInputError when a row has more or
  /// fewer cells than the header.
  static CsvTable parse(std::string_view text, const std::string& name);
  /// Reads `path`; a missing file gives an empty table unless `required`. Required files must
  /// exist and have at least one data row.
  static CsvTable read(const std::string& path, bool required);

  const std::string& name() const { return name_; }
  std::size_t rows() const { return rows_.size(); }
  bool empty() const { return rows_.empty(); }
  bool has_column(std::string_view column) const;
  /// Index of `column`; throws DemoInputError naming the file when it has no such column.
  std::size_t column(std::string_view column) const;
  const std::string& text(std::size_t row, std::size_t col) const { return rows_[row].cells[col]; }
  /// The cell as a finite number; throws DemoInputError (file, line, column) otherwise.
  double number(std::size_t row, std::size_t col) const;
  /// The cell as a 64-bit integer (nanosecond stamps exceed a double's exact range).
  std::int64_t integer(std::size_t row, std::size_t col) const;

 private:
  struct Row {
    std::size_t line = 0;
    std::vector<std::string> cells;
  };
  [[noreturn]] void bad_cell(std::size_t row, std::size_t col, const char* what) const;
  std::string name_;
  std::vector<std::string> header_;
  std::vector<Row> rows_;
};

/// The demo logger's files in `dir`: states.csv and events.csv are required; joints.csv
/// (only with --log-joints) and replies.csv (only with horizon queries) may be absent.
struct DemoLogs {
  CsvTable joints, states, events, replies;
};
DemoLogs read_demo_logs(const std::string& dir);

}  // namespace gaitcast::demo

#include "demo_log.hpp"

#include <charconv>
#include <fstream>
#include <sstream>

#include "data/text_table.hpp"

namespace gaitcast::demo {

CsvTable CsvTable::parse(std::string_view text, const std::string& name) {
  CsvTable t;
  t.name_ = name;
  detail::LineCursor lines(text);
  std::string_view line;
  std::vector<detail::Field> fields;
  if (!lines.next_nonblank(line)) return t;
  const std::size_t columns = detail::split_delimited(line, ',', fields, 4096);
  if (columns > fields.size()) throw DemoInputError(name + ": header has too many columns");
  for (const auto& f : fields) t.header_.emplace_back(f.text);
  while (lines.next(line)) {
    if (detail::is_blank(line)) continue;
    // Cells may be empty (an unavailable angle or event time): split without dropping them.
    Row row;
    row.line = lines.line_number();
    std::size_t begin = 0;
    for (;;) {
      const std::size_t end = line.find(',', begin);
      row.cells.emplace_back(detail::trim(line.substr(begin, end == std::string_view::npos ? end : end - begin)));
      if (end == std::string_view::npos || row.cells.size() > t.header_.size()) break;
      begin = end + 1;
    }
    if (row.cells.size() != t.header_.size()) {
      throw DemoInputError(name + " line " + std::to_string(row.line) + ": " +
                           (row.cells.size() > t.header_.size() ? "more" : "fewer") + " cells than the " +
                           std::to_string(t.header_.size()) + " columns of its header (a truncated or foreign file?)");
    }
    t.rows_.push_back(std::move(row));
  }
  return t;
}

CsvTable CsvTable::read(const std::string& path, bool required) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (required) throw DemoInputError(path + " not found");
    CsvTable t;
    t.name_ = path;
    return t;
  }
  std::ostringstream text;
  text << in.rdbuf();
  CsvTable t = parse(text.str(), path);
  if (required && t.empty()) throw DemoInputError(path + " has no data rows");
  return t;
}

bool CsvTable::has_column(std::string_view column) const {
  for (const auto& h : header_)
    if (h == column) return true;
  return false;
}

std::size_t CsvTable::column(std::string_view column) const {
  for (std::size_t i = 0; i < header_.size(); ++i)
    if (header_[i] == column) return i;
  throw DemoInputError(name_ + ": no column '" + std::string(column) + "' (not a gaitcast-demo-logger file?)");
}

void CsvTable::bad_cell(std::size_t row, std::size_t col, const char* what) const {
  throw DemoInputError(name_ + " line " + std::to_string(rows_[row].line) + ", column " + header_[col] + ": " + what +
                       " " + detail::quote(rows_[row].cells[col]));
}

double CsvTable::number(std::size_t row, std::size_t col) const {
  double v = 0.0;
  if (detail::parse_number(text(row, col), v) != detail::NumberStatus::Ok) bad_cell(row, col, "not a finite number:");
  return v;
}

std::int64_t CsvTable::integer(std::size_t row, std::size_t col) const {
  const std::string& s = text(row, col);
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || s.empty()) bad_cell(row, col, "not an integer:");
  return v;
}

DemoLogs read_demo_logs(const std::string& dir) {
  DemoLogs logs;
  logs.joints = CsvTable::read(dir + "/joints.csv", false);
  logs.states = CsvTable::read(dir + "/states.csv", true);
  logs.events = CsvTable::read(dir + "/events.csv", true);
  logs.replies = CsvTable::read(dir + "/replies.csv", false);
  return logs;
}

}  // namespace gaitcast::demo

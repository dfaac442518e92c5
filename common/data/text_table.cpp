#include "data/text_table.hpp"

#include <charconv>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "data/trial_io.hpp"

namespace gaitcast::detail {

namespace fs = std::filesystem;

std::string read_text_file(const std::string& path, const char* what) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (st.type() == fs::file_type::not_found) throw TrialFormatError(path, 0, 0, std::string(what) + " not found");
  if (ec) throw TrialFormatError(path, 0, 0, "cannot access " + std::string(what) + ": " + ec.message());
  if (!fs::is_regular_file(st)) throw TrialFormatError(path, 0, 0, std::string(what) + " is not a regular file");
  const auto size = fs::file_size(path, ec);
  if (ec) throw TrialFormatError(path, 0, 0, "cannot read " + std::string(what) + ": " + ec.message());
  if (size > kMaxFileBytes) {
    throw TrialFormatError(path, 0, 0,
                           std::string(what) + " too large: " + std::to_string(size) + " bytes (limit " +
                               std::to_string(kMaxFileBytes) + ")");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw TrialFormatError(path, 0, 0, "cannot open " + std::string(what));
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  // A file that shrank while being read is a read error, not a shorter trial.
  if (in.gcount() != static_cast<std::streamsize>(text.size())) {
    throw TrialFormatError(path, 0, 0, "cannot read " + std::string(what) + ": short read");
  }
  return text;
}

LineCursor::LineCursor(std::string_view text) : text_(text) {
  constexpr std::string_view kBom = "\xEF\xBB\xBF";
  if (text_.substr(0, kBom.size()) == kBom) pos_ = kBom.size();
}

bool LineCursor::next(std::string_view& line) {
  if (pos_ >= text_.size()) return false;
  const std::size_t nl = text_.find('\n', pos_);
  const std::size_t end = nl == std::string_view::npos ? text_.size() : nl;
  line = text_.substr(pos_, end - pos_);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  pos_ = nl == std::string_view::npos ? text_.size() : nl + 1;
  ++line_;
  return true;
}

bool LineCursor::next_nonblank(std::string_view& line) {
  while (next(line)) {
    if (!is_blank(line)) return true;
  }
  return false;
}

namespace {
bool is_space(char c) { return c == ' ' || c == '\t'; }
}  // namespace

std::string_view trim(std::string_view s) {
  std::size_t b = 0;
  std::size_t e = s.size();
  while (b < e && is_space(s[b])) ++b;
  while (e > b && is_space(s[e - 1])) --e;
  return s.substr(b, e - b);
}

bool is_blank(std::string_view line) { return trim(line).empty(); }

std::size_t split_delimited(std::string_view line, char delim, std::vector<Field>& out, std::size_t max_stored) {
  out.clear();
  const std::size_t last_delim = line.rfind(delim);
  if (last_delim != std::string_view::npos && trim(line.substr(last_delim + 1)).empty()) {
    line = line.substr(0, last_delim);  // one trailing delimiter: not a cell
  }
  std::size_t count = 0;
  std::size_t start = 0;
  while (true) {
    const std::size_t d = line.find(delim, start);
    const std::size_t end = d == std::string_view::npos ? line.size() : d;
    if (out.size() < max_stored) {
      std::size_t b = start;
      std::size_t e = end;
      while (b < e && is_space(line[b])) ++b;
      while (e > b && is_space(line[e - 1])) --e;
      out.push_back(Field{line.substr(b, e - b), b + 1});
    }
    ++count;
    if (d == std::string_view::npos) break;
    start = d + 1;
  }
  return count;
}

std::size_t split_whitespace(std::string_view line, std::vector<Field>& out, std::size_t max_stored) {
  out.clear();
  std::size_t count = 0;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    if (i >= line.size()) break;
    const std::size_t b = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    if (out.size() < max_stored) out.push_back(Field{line.substr(b, i - b), b + 1});
    ++count;
  }
  return count;
}

NumberStatus parse_number(std::string_view text, double& value) {
  if (text.empty()) return NumberStatus::Empty;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  // from_chars rejects a leading '+', which some exporters write.
  if (*first == '+' && text.size() > 1 && first[1] != '-' && first[1] != '+') ++first;
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(first, last, v, std::chars_format::general);
  if (ec == std::errc::invalid_argument || ptr != last) return NumberStatus::NotANumber;
  if (ec == std::errc::result_out_of_range) return NumberStatus::OutOfRange;
  if (!std::isfinite(v)) return NumberStatus::NonFinite;
  value = v;
  return NumberStatus::Ok;
}

double parse_cell(const std::string& file, std::size_t line, const Field& field, std::string_view column_name) {
  double v = 0.0;
  const std::string col = "'" + std::string(column_name) + "'";
  switch (parse_number(field.text, v)) {
    case NumberStatus::Ok: return v;
    case NumberStatus::Empty: throw TrialFormatError(file, line, field.column, "empty cell in column " + col);
    case NumberStatus::NotANumber:
      throw TrialFormatError(file, line, field.column, "non-numeric value " + quote(field.text) + " in column " + col);
    case NumberStatus::NonFinite:
      throw TrialFormatError(file, line, field.column,
                             "non-finite value " + quote(field.text) + " (NaN/Inf) in column " + col);
    case NumberStatus::OutOfRange:
      throw TrialFormatError(file, line, field.column,
                             "value " + quote(field.text) + " out of the range of double in column " + col);
  }
  return v;  // unreachable; keeps -Wreturn-type quiet
}

PrintedPrecision printed_precision(std::string_view text) {
  std::size_t i = 0;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
  int decimals = 0;
  int sig = 0;
  bool after_point = false;
  bool leading = true;
  for (; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '.') {
      after_point = true;
      continue;
    }
    if (c < '0' || c > '9') break;
    if (after_point) ++decimals;
    if (c != '0') leading = false;
    if (!leading) ++sig;
  }
  long exp10 = 0;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    bool neg = false;
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) neg = text[i++] == '-';
    // Clamped: "0e99999999999" is a valid (zero) number and must not overflow here.
    for (; i < text.size() && text[i] >= '0' && text[i] <= '9'; ++i) {
      if (exp10 < 100000) exp10 = exp10 * 10 + (text[i] - '0');
    }
    if (neg) exp10 = -exp10;
  }
  PrintedPrecision p;
  p.last_digit_exp = static_cast<int>(exp10 - decimals);
  p.significant_digits = sig;
  return p;
}

std::string join_header(const std::vector<std::string_view>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += ',';
    out += names[i];
  }
  return out;
}

void check_csv_header(const std::string& file, std::size_t line_no, std::string_view line,
                      const std::vector<std::string_view>& expected, std::vector<Field>& scratch) {
  split_delimited(line, ',', scratch, expected.size() + 1);
  double ignored = 0.0;
  const NumberStatus first = parse_number(scratch.front().text, ignored);
  if (first == NumberStatus::Ok || first == NumberStatus::NonFinite || first == NumberStatus::OutOfRange) {
    throw TrialFormatError(file, line_no, 1,
                           "missing header: expected '" + join_header(expected) + "', found data " +
                               quote(line, 120));
  }
  for (std::size_t i = 0; i < expected.size() || i < scratch.size(); ++i) {
    if (i < expected.size() && i < scratch.size() && scratch[i].text == expected[i]) continue;
    const std::size_t col = i < scratch.size() ? scratch[i].column : end_column(line);
    throw TrialFormatError(file, line_no, col,
                           "wrong header: expected '" + join_header(expected) + "', found " + quote(line, 120));
  }
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string quote(std::string_view text, std::size_t max_bytes) {
  std::string out = "'";
  for (std::size_t i = 0; i < text.size() && i < max_bytes; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    out += (c >= 0x20 && c < 0x7F) ? static_cast<char>(c) : '?';
  }
  if (text.size() > max_bytes) out += "...";
  out += "'";
  return out;
}

}  // namespace gaitcast::detail

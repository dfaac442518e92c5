#pragma once
/// @file text_table.hpp
/// @brief Internal: hostile-input-safe pieces shared by the CSV and OpenSim readers (lines,
/// fields, numbers, printed precision). Not part of the public API.
///
/// Everything works on a file already in memory (std::string_view), so there is no stream
/// state to get wrong, no line-length limit and no allocation per cell. Numbers go through
/// std::from_chars (locale-independent, no UB on overflow).

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace gaitcast::detail {

/// Largest file the readers accept; far above any gait trial, small enough to fail clearly
/// instead of exhausting memory on a wrong path.
constexpr std::size_t kMaxFileBytes = std::size_t{1} << 30;

/// Reads a whole file. Throws TrialFormatError(path, 0, 0, ...) when it is missing, not a
/// regular file, unreadable or larger than kMaxFileBytes. `what` names the file's role in the
/// message ("angles file", "events file").
std::string read_text_file(const std::string& path, const char* what);

/// Iterates the lines of a text: accepts LF and CRLF, strips a UTF-8 byte order mark, counts
/// 1-based line numbers (blank lines included, so numbers match an editor's).
class LineCursor {
 public:
  explicit LineCursor(std::string_view text);
  /// Next line without its terminator; false at the end of the text.
  bool next(std::string_view& line);
  /// Next line that is not blank (only spaces/tabs); false at the end.
  bool next_nonblank(std::string_view& line);
  std::size_t line_number() const { return line_; }  ///< of the line last returned

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_ = 0;
};

/// One cell: text without surrounding spaces/tabs and the 1-based byte column where it starts.
struct Field {
  std::string_view text;
  std::size_t column = 1;
};

/// Splits at `delim`, trimming each cell. One trailing empty cell (a trailing comma, as
/// spreadsheets write) is dropped, so "a,b," has two cells. Stores at most `max_stored` cells in
/// `out` (reusing its storage) and returns the total count, so a hostile line of a billion commas
/// costs no memory.
std::size_t split_delimited(std::string_view line, char delim, std::vector<Field>& out, std::size_t max_stored);
/// Splits at runs of spaces/tabs (OpenSim data), no empty cells; same storage rule.
std::size_t split_whitespace(std::string_view line, std::vector<Field>& out, std::size_t max_stored);

bool is_blank(std::string_view line);
std::string_view trim(std::string_view s);
/// Column just past the end of the line, for "a cell is missing here" errors.
inline std::size_t end_column(std::string_view line) { return line.size() + 1; }

enum class NumberStatus { Ok, Empty, NotANumber, NonFinite, OutOfRange };
/// Parses a whole cell as a decimal number (optional sign, fraction, exponent). NaN/Inf spellings
/// give NonFinite, overflow/underflow of double gives OutOfRange, trailing junk NotANumber.
NumberStatus parse_number(std::string_view text, double& value);

/// Parses a numeric cell or throws TrialFormatError with the cell's line and column and a message
/// naming the column and the offending text.
double parse_cell(const std::string& file, std::size_t line, const Field& field, std::string_view column_name);

/// How precisely a number was printed: the power of ten of its last mantissa digit
/// ("29.9933" -> -4, "1.5e-3" -> -4) and its count of significant digits ("0.00833333" -> 6).
struct PrintedPrecision {
  int last_digit_exp = 0;
  int significant_digits = 0;
};
/// `text` must already be a valid number (parse_number returned Ok).
PrintedPrecision printed_precision(std::string_view text);

/// Checks a CSV header line against `expected`. Throws TrialFormatError: "missing header" when
/// the line starts with a number (data where the header should be), "wrong header" otherwise;
/// both name the expected header. `scratch` is reused storage.
void check_csv_header(const std::string& file, std::size_t line_no, std::string_view line,
                      const std::vector<std::string_view>& expected, std::vector<Field>& scratch);
/// The expected header joined with commas, for messages.
std::string join_header(const std::vector<std::string_view>& names);

/// Compact number for messages (%.6g).
std::string num(double v);

/// Text for an error message: quoted, at most `max_bytes` bytes (then "..."), non-printable bytes
/// shown as '?' so hostile input cannot garble a terminal or log.
std::string quote(std::string_view text, std::size_t max_bytes = 40);

}  // namespace gaitcast::detail

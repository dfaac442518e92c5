// A trial written as CSV (angles and events, optionally altered) and read back: the fixture of
// test_trial_io.cpp and test_trial_events_io.cpp.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "data/trial_io.hpp"
#include "trial_fixtures.hpp"

namespace gaitcast {
namespace {

using test::contains;
using test::format_error;
using test::TempFolder;

// Line of data row i (the header is line 1).
inline std::size_t row_line(std::size_t i) { return i + 2; }
// 1-based column of `part` in `line`.
inline std::size_t col_of(const std::string& line, const std::string& part) { return line.find(part) + 1; }

// Writes angles (rows, optionally replaced) and events, then reads them back.
struct CsvCase {
  TempFolder dir;
  std::vector<std::string> rows = test::angle_rows();
  std::string events = test::good_events();
  std::string header = test::kHeader;
  Trial read(const TrialReadOptions& opt = {}) {
    dir.write("s01_walk.csv", test::join_rows(rows, header));
    dir.write("s01_walk_events.csv", events);
    return read_trial(dir.file("s01_walk.csv"), opt);
  }
  std::optional<TrialFormatError> error(const TrialReadOptions& opt = {}) {
    return format_error([&] { read(opt); });
  }
};

}  // namespace
}  // namespace gaitcast

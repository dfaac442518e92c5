#pragma once
/// @file trial_assembly.hpp
/// @brief Internal: the format-independent half of reading a trial. The CSV and OpenSim parsers
/// collect RawSamples; build_trial() checks time and duration and builds the Trial,
/// attach_events() adds the events file.

#include <array>
#include <climits>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "data/trial_io.hpp"

namespace gaitcast::detail {

/// Samples as parsed, with where each time cell came from (for error positions).
struct RawSamples {
  std::vector<double> time_s;
  std::vector<std::size_t> line;    ///< 1-based line of each sample
  std::vector<std::size_t> column;  ///< 1-based column of its time cell
  std::vector<std::array<double, kChannels>> angles_rad;
  std::size_t last_line = 0;        ///< last line of the file (for "too short" errors)
  // Print precision of the time column (see trial_io.hpp, "Uniform time").
  int min_last_digit_exp = INT_MAX;
  int max_significant_digits = 0;

  void add_time_text(std::string_view text);
};

/// Throws std::invalid_argument naming the field when an option is out of range.
void validate(const TrialReadOptions& options);

/// Checks strictly increasing and uniform time and the minimum duration, then builds the Trial
/// (without events). Throws TrialFormatError.
Trial build_trial(RawSamples&& raw, const std::string& angles_name, const TrialReadOptions& options);
/// Reads the events (`events_text` of `events_name`) into `trial` and, if required, checks for one
/// full stride. Throws TrialFormatError.
void attach_events(Trial& trial, std::string_view events_text, const std::string& events_name,
                   const TrialReadOptions& options);

}  // namespace gaitcast::detail

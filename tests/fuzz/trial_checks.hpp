#pragma once
// What every successfully parsed trial must satisfy (data/trial.hpp) and what every refusal
// must look like (data/trial_io.hpp): the oracle of the trial and events fuzzers.
#include <cmath>
#include <string>
#include <string_view>

#include "data/trial_io.hpp"
#include "fuzz_support.hpp"

namespace gaitcast::fuzz {

inline void check_trial(const Trial& t, const TrialReadOptions& opt) {
  const Eigen::Index n = t.samples();
  GAITCAST_FUZZ_CHECK(n >= 2, std::to_string(n) + " samples");
  GAITCAST_FUZZ_CHECK(t.angles_rad.rows() == n, "angle rows");
  GAITCAST_FUZZ_CHECK(std::isfinite(t.rate_hz) && t.rate_hz > 0.0, std::to_string(t.rate_hz));
  GAITCAST_FUZZ_CHECK(t.time_s.allFinite() && t.angles_rad.allFinite(), "non-finite trial value");
  for (Eigen::Index i = 1; i < n; ++i) {
    GAITCAST_FUZZ_CHECK(t.time_s(i) > t.time_s(i - 1), "time not increasing at row " + std::to_string(i));
  }
  GAITCAST_FUZZ_CHECK(t.duration_s() >= opt.min_duration_s, "shorter than min_duration_s");
  for (std::size_t i = 0; i < t.events.size(); ++i) {
    const double te = t.events[i].time_s;
    GAITCAST_FUZZ_CHECK(te >= t.time_s(0) && te <= t.time_s(n - 1), "event outside the trial");
    if (i > 0) GAITCAST_FUZZ_CHECK(te >= t.events[i - 1].time_s, "events not sorted");
  }
}

/// An error must name one of the two inputs and a line that exists (or the line just past the
/// end, 0 when not applicable), with a non-empty message.
inline void check_error(const TrialFormatError& e, std::string_view a_text, const std::string& a_name,
                        std::string_view b_text, const std::string& b_name) {
  GAITCAST_FUZZ_CHECK(e.file() == a_name || e.file() == b_name, e.what());
  const std::size_t lines = count_lines(e.file() == a_name ? a_text : b_text);
  GAITCAST_FUZZ_CHECK(e.line() <= lines + 1, e.what());
  GAITCAST_FUZZ_CHECK(!e.message().empty(), "empty message");
}

}  // namespace gaitcast::fuzz

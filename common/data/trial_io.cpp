// Format-independent trial reading: error type, paths, events, time checks, dispatch.
// The CSV angles reader and writer are in trial_csv.cpp, OpenSim in opensim_io.cpp, folder
// loading in dataset.cpp, the low-level text handling in text_table.cpp.
#include "data/trial_io.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "data/text_table.hpp"
#include "data/trial_assembly.hpp"

namespace gaitcast {

namespace fs = std::filesystem;
using detail::Field;
using detail::LineCursor;
using detail::num;
using detail::quote;

TrialFormatError::TrialFormatError(std::string file, std::size_t line, std::size_t column,
                                   const std::string& message)
    : std::runtime_error(file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + message),
      file_(std::move(file)),
      line_(line),
      column_(column),
      message_(message) {}

std::string events_path_for(const std::string& angles_path) {
  const fs::path p(angles_path);
  return (p.parent_path() / (p.stem().string() + "_events.csv")).string();
}

std::string subject_id_from_path(const std::string& path) {
  // No '_' in the name: the whole stem is the subject (one trial per subject).
  const std::string stem = fs::path(path).stem().string();
  return stem.substr(0, stem.find('_'));
}

namespace {

const std::vector<std::string_view> kEventsHeader = {"time_s", "side", "event"};

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::vector<EventMark> parse_events_impl(std::string_view text, const std::string& name, double t_begin,
                                         double t_end, double slack_s, std::size_t& last_line) {
  if (!std::isfinite(t_begin) || !std::isfinite(t_end) || t_begin > t_end) {
    throw std::invalid_argument("parse_events_csv: time range [" + num(t_begin) + ", " + num(t_end) +
                                "] must be finite with t_begin <= t_end");
  }
  if (!std::isfinite(slack_s) || slack_s < 0.0) {
    throw std::invalid_argument("parse_events_csv: slack_s = " + num(slack_s) + " must be finite and >= 0");
  }
  LineCursor cursor(text);
  std::string_view line;
  std::vector<Field> f;
  if (!cursor.next_nonblank(line)) {
    throw TrialFormatError(name, 1, 1, "empty events file: expected header '" + detail::join_header(kEventsHeader) + "'");
  }
  detail::check_csv_header(name, cursor.line_number(), line, kEventsHeader, f);

  std::vector<EventMark> events;
  while (cursor.next_nonblank(line)) {
    const std::size_t ln = cursor.line_number();
    const std::size_t cells = detail::split_delimited(line, ',', f, kEventsHeader.size() + 1);
    if (cells != kEventsHeader.size()) {
      const std::size_t col = cells > kEventsHeader.size() ? f[kEventsHeader.size()].column : detail::end_column(line);
      throw TrialFormatError(name, ln, col,
                             "wrong number of columns: expected 3 (time_s,side,event), found " + std::to_string(cells));
    }
    EventMark ev;
    ev.time_s = detail::parse_cell(name, ln, f[0], "time_s");
    const auto leg = parse_leg(f[1].text);
    if (!leg) throw TrialFormatError(name, ln, f[1].column, "unknown side " + quote(f[1].text) + " (expected L or R)");
    const auto kind = parse_event(f[2].text);
    if (!kind) {
      throw TrialFormatError(name, ln, f[2].column, "unknown event " + quote(f[2].text) + " (expected IC, FF, HO or TO)");
    }
    if (ev.time_s < t_begin - slack_s || ev.time_s > t_end + slack_s) {
      throw TrialFormatError(name, ln, f[0].column,
                             "event at t = " + num(ev.time_s) + " s is outside the trial's time range [" +
                                 num(t_begin) + ", " + num(t_end) + "] s");
    }
    ev.time_s = std::clamp(ev.time_s, t_begin, t_end);
    ev.leg = *leg;
    ev.event = *kind;
    events.push_back(ev);
  }
  last_line = cursor.line_number();
  // Stable: simultaneous events keep the file's order, so results do not depend on the sort.
  std::stable_sort(events.begin(), events.end(),
                   [](const EventMark& a, const EventMark& b) { return a.time_s < b.time_s; });
  return events;
}

double pow10_clamped(int e) { return std::pow(10.0, static_cast<double>(std::clamp(e, -400, 400))); }

}  // namespace

std::vector<EventMark> parse_events_csv(std::string_view text, const std::string& name, double t_begin,
                                        double t_end, double slack_s) {
  std::size_t last_line = 0;
  return parse_events_impl(text, name, t_begin, t_end, slack_s, last_line);
}

std::vector<EventMark> read_events_csv(const std::string& events_path, double t_begin, double t_end,
                                       double slack_s) {
  const std::string text = detail::read_text_file(events_path, "events file");
  return parse_events_csv(text, events_path, t_begin, t_end, slack_s);
}

std::vector<EventMark> read_events_csv(const std::string& events_path, double t_begin, double t_end) {
  return read_events_csv(events_path, t_begin, t_end, 0.0);
}

Trial read_trial(const std::string& angles_path, const TrialReadOptions& options) {
  const std::string ext = lower_extension(angles_path);
  if (ext == ".csv") return read_trial_csv(angles_path, events_path_for(angles_path), options);
  if (ext == ".mot" || ext == ".sto") return read_opensim(angles_path, events_path_for(angles_path), options);
  throw TrialFormatError(angles_path, 0, 0,
                         "unsupported file extension " + quote(ext) + " (expected .csv, .mot or .sto)");
}

namespace detail {

void RawSamples::add_time_text(std::string_view text) {
  const PrintedPrecision p = printed_precision(text);
  min_last_digit_exp = std::min(min_last_digit_exp, p.last_digit_exp);
  max_significant_digits = std::max(max_significant_digits, p.significant_digits);
}

void validate(const TrialReadOptions& o) {
  if (!std::isfinite(o.uniform_time_tolerance) || o.uniform_time_tolerance < 0.0 || o.uniform_time_tolerance >= 1.0) {
    throw std::invalid_argument("TrialReadOptions.uniform_time_tolerance = " + num(o.uniform_time_tolerance) +
                                ": must be in [0, 1)");
  }
  if (!std::isfinite(o.min_duration_s) || o.min_duration_s < 0.0) {
    throw std::invalid_argument("TrialReadOptions.min_duration_s = " + num(o.min_duration_s) +
                                ": must be finite and >= 0");
  }
}

Trial build_trial(RawSamples&& raw, const std::string& angles_name, const TrialReadOptions& options) {
  const std::size_t n = raw.time_s.size();
  const auto& t = raw.time_s;
  if (n < 2) {
    throw TrialFormatError(angles_name, raw.last_line, 0,
                           "trial too short: " + std::to_string(n) + " sample(s), need at least 2 and min_duration_s = " +
                               num(options.min_duration_s) + " s");
  }
  for (std::size_t i = 1; i < n; ++i) {
    if (!(t[i] > t[i - 1])) {
      throw TrialFormatError(angles_name, raw.line[i], raw.column[i],
                             "time not increasing: t = " + num(t[i]) + " s follows t = " + num(t[i - 1]) +
                                 " s on line " + std::to_string(raw.line[i - 1]));
    }
  }
  const double span = t[n - 1] - t[0];
  const double dt = span / static_cast<double>(n - 1);
  if (!std::isfinite(span) || !(dt > 0.0) || !std::isfinite(1.0 / dt)) {
    throw TrialFormatError(angles_name, raw.line[n - 1], raw.column[n - 1],
                           "time span " + num(t[0]) + " .. " + num(t[n - 1]) + " s gives no usable sampling interval");
  }

  // Half a unit in the last printed digit of a time cell; capped so that a coarsely printed
  // column cannot hide a missing sample.
  const double q_fixed = raw.min_last_digit_exp == INT_MAX ? 0.0 : 0.5 * pow10_clamped(raw.min_last_digit_exp);
  const auto print_precision = [&](double v) {
    double q_sig = 0.0;
    if (v != 0.0 && raw.max_significant_digits > 0) {
      const int e = static_cast<int>(std::floor(std::log10(std::fabs(v))));
      q_sig = 0.5 * pow10_clamped(e - raw.max_significant_digits + 1);
    }
    return std::min(0.1 * dt, std::max(q_fixed, q_sig));
  };
  const double mean_error = (print_precision(t[0]) + print_precision(t[n - 1])) / static_cast<double>(n - 1);
  bool uniform = true;
  for (std::size_t i = 1; i < n && uniform; ++i) {
    const double allowed = options.uniform_time_tolerance * dt + print_precision(t[i]) + print_precision(t[i - 1]) +
                           mean_error;
    uniform = std::fabs((t[i] - t[i - 1]) - dt) <= allowed;
  }
  if (!uniform) {
    // One gap skews the mean and so every interval; point at the interval furthest from the
    // median instead, which is where the file is actually wrong.
    std::vector<double> intervals(n - 1);
    for (std::size_t i = 1; i < n; ++i) intervals[i - 1] = t[i] - t[i - 1];
    std::vector<double> sorted = intervals;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    const double median = sorted[sorted.size() / 2];
    std::size_t worst = 1;
    for (std::size_t i = 2; i < n; ++i) {
      if (std::fabs(intervals[i - 1] - median) > std::fabs(intervals[worst - 1] - median)) worst = i;
    }
    const double interval = intervals[worst - 1];
    throw TrialFormatError(angles_name, raw.line[worst], raw.column[worst],
                           "non-uniform time: interval " + num(interval) +
                               " s before this sample differs from the median interval " + num(median) + " s by " +
                               num(100.0 * std::fabs(interval - median) / median) + " % (uniform_time_tolerance " +
                               num(100.0 * options.uniform_time_tolerance) +
                               " % of the mean interval plus print precision of the time column)");
  }
  if (span < options.min_duration_s) {
    throw TrialFormatError(angles_name, raw.line[n - 1], raw.column[n - 1],
                           "trial too short: " + num(span) + " s (" + std::to_string(n) +
                               " samples), need at least min_duration_s = " + num(options.min_duration_s) + " s");
  }

  Trial trial;
  trial.path = angles_name;
  trial.subject_id = subject_id_from_path(angles_name);
  trial.trial_name = fs::path(angles_name).stem().string();
  trial.rate_hz = 1.0 / dt;
  trial.time_s.resize(static_cast<Eigen::Index>(n));
  trial.angles_rad.resize(static_cast<Eigen::Index>(n), kChannels);
  for (std::size_t i = 0; i < n; ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    trial.time_s(r) = t[0] + static_cast<double>(i) * dt;
    for (int c = 0; c < kChannels; ++c) trial.angles_rad(r, c) = raw.angles_rad[i][static_cast<std::size_t>(c)];
  }
  trial.time_s(static_cast<Eigen::Index>(n - 1)) = t[n - 1];  // exact end, whatever the rounding of i*dt
  return trial;
}

void attach_events(Trial& trial, std::string_view events_text, const std::string& events_name,
                   const TrialReadOptions& options) {
  std::size_t events_last_line = 0;
  const Eigen::Index n = trial.samples();
  trial.events = parse_events_impl(events_text, events_name, trial.time_s(0), trial.time_s(n - 1), 0.5 * trial.dt(),
                                   events_last_line);
  trial.events_path = events_name;
  if (options.require_full_stride) {
    int ics[kLegs] = {0, 0};
    for (const auto& ev : trial.events) {
      if (ev.event == GaitEvent::IC) ++ics[static_cast<int>(ev.leg)];
    }
    if (ics[0] < 2 && ics[1] < 2) {
      throw TrialFormatError(events_name, events_last_line, 0,
                             "trial too short for one stride: need two IC events on one leg, found " +
                                 std::to_string(ics[0]) + " left and " + std::to_string(ics[1]) + " right");
    }
  }
}

}  // namespace detail
}  // namespace gaitcast

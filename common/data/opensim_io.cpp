// OpenSim motion/storage files (.mot, .sto): header block up to `endheader`, a line of column
// labels, then whitespace-separated rows. Only the sagittal columns gaitcast needs are read.
#include <cctype>
#include <string>

#include "data/text_table.hpp"
#include "data/trial_assembly.hpp"
#include "data/trial_io.hpp"

namespace gaitcast {

using detail::Field;
using detail::quote;

namespace {

// Column label for each gaitcast channel, in channel() order.
constexpr std::string_view kOpenSimChannel[kChannels] = {"hip_flexion_l", "knee_angle_l", "ankle_angle_l",
                                                         "hip_flexion_r", "knee_angle_r", "ankle_angle_r"};
constexpr std::string_view kTimeLabel = "time";
// Full-body OpenSim results have a few hundred columns; far more means a corrupt file.
constexpr std::size_t kMaxColumns = 100000;

std::string lower(std::string_view s) {
  std::string out(s);
  for (auto& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

Trial parse_motion(std::string_view motion_text, const std::string& motion_name, const TrialReadOptions& options) {
  detail::LineCursor cursor(motion_text);
  std::string_view line;
  bool in_degrees = true;  // OpenSim's default for .mot; `inDegrees=no` marks radians
  bool header_done = false;
  while (cursor.next(line)) {
    const std::string_view t = detail::trim(line);
    if (lower(t) == "endheader") {
      header_done = true;
      break;
    }
    const std::size_t eq = t.find('=');
    if (eq == std::string_view::npos) continue;  // the first line is a free-form name
    if (lower(detail::trim(t.substr(0, eq))) != "indegrees") continue;
    const std::string_view value = detail::trim(t.substr(eq + 1));
    const std::size_t col = static_cast<std::size_t>(value.data() - line.data()) + 1;
    const std::string v = lower(value);
    if (v == "yes") {
      in_degrees = true;
    } else if (v == "no") {
      in_degrees = false;
    } else {
      throw TrialFormatError(motion_name, cursor.line_number(), col,
                             "inDegrees must be 'yes' or 'no', found " + quote(value));
    }
  }
  if (!header_done) {
    throw TrialFormatError(motion_name, cursor.line_number(), 0,
                           "missing 'endheader' line: an OpenSim .mot/.sto file starts with a header block ending in "
                           "'endheader'");
  }

  std::vector<Field> f;
  if (!cursor.next_nonblank(line)) {
    throw TrialFormatError(motion_name, cursor.line_number() + 1, 1, "missing column labels after 'endheader'");
  }
  const std::size_t label_line = cursor.line_number();
  const std::size_t n_columns = detail::split_whitespace(line, f, kMaxColumns + 1);
  if (n_columns > kMaxColumns) {
    throw TrialFormatError(motion_name, label_line, f[kMaxColumns].column,
                           "too many columns: more than " + std::to_string(kMaxColumns));
  }
  // Index of each needed label among the file's columns.
  std::size_t channel_index[kChannels] = {};
  const auto find_label = [&](std::string_view label) {
    std::size_t found = n_columns;
    for (std::size_t i = 0; i < n_columns; ++i) {
      if (f[i].text != label) continue;
      if (found != n_columns) {
        throw TrialFormatError(motion_name, label_line, f[i].column,
                               "duplicate column '" + std::string(label) + "'");
      }
      found = i;
    }
    if (found == n_columns) {
      throw TrialFormatError(motion_name, label_line, 1,
                             "missing required column '" + std::string(label) + "' (needs time, hip_flexion_l/r, " +
                                 "knee_angle_l/r, ankle_angle_l/r; found " + quote(line, 120) + ")");
    }
    return found;
  };
  const std::size_t time_index = find_label(kTimeLabel);
  for (int c = 0; c < kChannels; ++c) channel_index[c] = find_label(kOpenSimChannel[c]);

  const double to_rad = in_degrees ? kDegToRad : 1.0;
  detail::RawSamples raw;
  while (cursor.next_nonblank(line)) {
    const std::size_t ln = cursor.line_number();
    const std::size_t cells = detail::split_whitespace(line, f, n_columns + 1);
    if (cells != n_columns) {
      const std::size_t col = cells > n_columns ? f[n_columns].column : detail::end_column(line);
      throw TrialFormatError(motion_name, ln, col,
                             "wrong number of columns: expected " + std::to_string(n_columns) +
                                 " (as in the labels on line " + std::to_string(label_line) + "), found " +
                                 std::to_string(cells));
    }
    const Field& time_cell = f[time_index];
    raw.time_s.push_back(detail::parse_cell(motion_name, ln, time_cell, kTimeLabel));
    raw.add_time_text(time_cell.text);
    raw.line.push_back(ln);
    raw.column.push_back(time_cell.column);
    std::array<double, kChannels> row{};
    for (int c = 0; c < kChannels; ++c) {
      const double v = detail::parse_cell(motion_name, ln, f[channel_index[c]], kOpenSimChannel[c]) * to_rad;
      const bool knee = c == channel(Leg::Left, Joint::Knee) || c == channel(Leg::Right, Joint::Knee);
      row[static_cast<std::size_t>(c)] = (knee && options.opensim_negate_knee) ? -v : v;
    }
    raw.angles_rad.push_back(row);
  }
  raw.last_line = cursor.line_number();
  return detail::build_trial(std::move(raw), motion_name, options);
}

}  // namespace

Trial parse_opensim(std::string_view motion_text, std::string_view events_text, const std::string& motion_name,
                    const std::string& events_name, const TrialReadOptions& options) {
  detail::validate(options);
  Trial trial = parse_motion(motion_text, motion_name, options);
  detail::attach_events(trial, events_text, events_name, options);
  return trial;
}

Trial read_opensim(const std::string& motion_path, const std::string& events_path, const TrialReadOptions& options) {
  detail::validate(options);
  Trial trial = parse_motion(detail::read_text_file(motion_path, "motion file"), motion_path, options);
  detail::attach_events(trial, detail::read_text_file(events_path, "events file"), events_path, options);
  return trial;
}

}  // namespace gaitcast

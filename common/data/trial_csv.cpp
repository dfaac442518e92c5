// The shared-data CSV format (../shared/data/README.md): angles reader and trial writer.
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "data/text_table.hpp"
#include "data/trial_assembly.hpp"
#include "data/trial_io.hpp"

namespace gaitcast {

namespace fs = std::filesystem;
using detail::Field;

namespace {

const std::vector<std::string_view> kAnglesHeader = {"time_s", "hip_l", "knee_l", "ankle_l",
                                                     "hip_r",  "knee_r", "ankle_r"};
static_assert(kChannels == 6, "the CSV header lists six channels");

// Shortest text that reads back to the same double.
void append_number(std::string& out, double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, res.ptr);
}

// Writes via a temporary name and rename, so a failure never leaves a truncated file.
void write_file_atomically(const fs::path& path, const std::string& text) {
  fs::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("write_trial_csv: cannot create " + tmp.string());
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out) {
      std::error_code ignored;
      fs::remove(tmp, ignored);
      throw std::runtime_error("write_trial_csv: cannot write " + tmp.string());
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw std::runtime_error("write_trial_csv: cannot rename " + tmp.string() + " to " + path.string() + ": " +
                             ec.message());
  }
}

void check_writable(const Trial& trial) {
  const std::string& name = trial.trial_name;
  if (name.empty() || name.find('/') != std::string::npos || name.find('\\') != std::string::npos || name == "." ||
      name == "..") {
    throw std::invalid_argument("write_trial_csv: trial_name '" + name + "' must be a plain non-empty file stem");
  }
  if (trial.time_s.size() != trial.angles_rad.rows() || trial.time_s.size() == 0) {
    throw std::invalid_argument("write_trial_csv: trial '" + name + "' has " + std::to_string(trial.time_s.size()) +
                                " times and " + std::to_string(trial.angles_rad.rows()) + " angle rows");
  }
  for (Eigen::Index r = 0; r < trial.time_s.size(); ++r) {
    if (!std::isfinite(trial.time_s(r))) {
      throw std::invalid_argument("write_trial_csv: trial '" + name + "' time at row " + std::to_string(r) +
                                  " is not finite");
    }
    for (int c = 0; c < kChannels; ++c) {
      if (!std::isfinite(trial.angles_rad(r, c))) {
        throw std::invalid_argument("write_trial_csv: trial '" + name + "' " + channel_name(c) + " at row " +
                                    std::to_string(r) + " is not finite");
      }
    }
  }
  for (const auto& ev : trial.events) {
    if (!std::isfinite(ev.time_s)) {
      throw std::invalid_argument("write_trial_csv: trial '" + name + "' has an event with non-finite time");
    }
  }
}

}  // namespace

namespace {

Trial parse_angles_csv(std::string_view angles_text, const std::string& angles_name, const TrialReadOptions& options) {
  detail::LineCursor cursor(angles_text);
  std::string_view line;
  std::vector<Field> f;
  if (!cursor.next_nonblank(line)) {
    throw TrialFormatError(angles_name, 1, 1, "empty file: expected header '" + detail::join_header(kAnglesHeader) + "'");
  }
  detail::check_csv_header(angles_name, cursor.line_number(), line, kAnglesHeader, f);

  detail::RawSamples raw;
  while (cursor.next_nonblank(line)) {
    const std::size_t ln = cursor.line_number();
    const std::size_t cells = detail::split_delimited(line, ',', f, kAnglesHeader.size() + 1);
    if (cells != kAnglesHeader.size()) {
      const std::size_t col = cells > kAnglesHeader.size() ? f[kAnglesHeader.size()].column : detail::end_column(line);
      throw TrialFormatError(angles_name, ln, col,
                             "wrong number of columns: expected " + std::to_string(kAnglesHeader.size()) + ", found " +
                                 std::to_string(cells));
    }
    raw.time_s.push_back(detail::parse_cell(angles_name, ln, f[0], "time_s"));
    raw.add_time_text(f[0].text);
    raw.line.push_back(ln);
    raw.column.push_back(f[0].column);
    std::array<double, kChannels> row{};
    for (int c = 0; c < kChannels; ++c) {
      const Field& cell = f[static_cast<std::size_t>(c) + 1];
      row[static_cast<std::size_t>(c)] = detail::parse_cell(angles_name, ln, cell, channel_name(c)) * kDegToRad;
    }
    raw.angles_rad.push_back(row);
  }
  raw.last_line = cursor.line_number();
  return detail::build_trial(std::move(raw), angles_name, options);
}

}  // namespace

Trial parse_trial_csv(std::string_view angles_text, std::string_view events_text, const std::string& angles_name,
                      const std::string& events_name, const TrialReadOptions& options) {
  detail::validate(options);
  Trial trial = parse_angles_csv(angles_text, angles_name, options);
  detail::attach_events(trial, events_text, events_name, options);
  return trial;
}

Trial read_trial_csv(const std::string& angles_path, const std::string& events_path, const TrialReadOptions& options) {
  detail::validate(options);
  // The angles file is checked before the events file is even opened: its errors come first.
  Trial trial = parse_angles_csv(detail::read_text_file(angles_path, "angles file"), angles_path, options);
  detail::attach_events(trial, detail::read_text_file(events_path, "events file"), events_path, options);
  return trial;
}

void write_trial_csv(const Trial& trial, const std::string& dir) {
  check_writable(trial);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("write_trial_csv: cannot create folder " + dir + ": " + ec.message());

  std::string text = detail::join_header(kAnglesHeader) + "\n";
  text.reserve(static_cast<std::size_t>(trial.samples()) * 128);
  for (Eigen::Index r = 0; r < trial.samples(); ++r) {
    append_number(text, trial.time_s(r));
    for (int c = 0; c < kChannels; ++c) {
      text += ',';
      append_number(text, trial.angles_rad(r, c) * kRadToDeg);
    }
    text += '\n';
  }
  std::string events = "time_s,side,event\n";
  for (const auto& ev : trial.events) {
    append_number(events, ev.time_s);
    events += ev.leg == Leg::Left ? ",L," : ",R,";
    events += to_string(ev.event);
    events += '\n';
  }
  const fs::path base(dir);
  write_file_atomically(base / (trial.trial_name + ".csv"), text);
  write_file_atomically(base / (trial.trial_name + "_events.csv"), events);
}

}  // namespace gaitcast

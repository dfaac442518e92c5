#pragma once
/// @file trial_io.hpp
/// @brief Reading and writing trials: the shared-data CSV format and OpenSim .mot/.sto files.
///
/// CSV format (../shared/data/README.md): `<subject>_<trial>.csv` with header
/// `time_s,hip_l,knee_l,ankle_l,hip_r,knee_r,ankle_r` (degrees) and `<subject>_<trial>_events.csv`
/// with header `time_s,side,event` (side L/R, event IC/FF/HO/TO).
/// OpenSim: `.mot`/`.sto` with a header block ending in `endheader`, a tab/space separated
/// column line containing `time` and `hip_flexion_l/r`, `knee_angle_l/r`, `ankle_angle_l/r`
/// (degrees unless `inDegrees=no`); events come from `<stem>_events.csv` beside it.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "data/trial.hpp"

namespace gaitcast {

/// A malformed input file. what() reads "<file>:<line>:<column>: <message>"; line and column
/// are 1-based, 0 when not applicable (e.g. a missing file).
class TrialFormatError : public std::runtime_error {
 public:
  TrialFormatError(std::string file, std::size_t line, std::size_t column, const std::string& message);
  const std::string& file() const { return file_; }
  std::size_t line() const { return line_; }
  std::size_t column() const { return column_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  std::size_t line_;
  std::size_t column_;
  std::string message_;
};

struct TrialReadOptions {
  /// Relative tolerance on the sampling interval for "uniform time" (files print time with
  /// limited digits, e.g. 0.00833333 at 120 Hz).
  double uniform_time_tolerance = 1e-3;
  /// A trial must be at least this long to contain one stride.
  double min_duration_s = 0.5;
  /// ... and must contain at least two IC events on one leg (one full stride).
  bool require_full_stride = true;
};

/// Events file path beside an angles file: `<dir>/<stem>_events.csv`.
std::string events_path_for(const std::string& angles_path);
/// Subject id from a file path: file name up to the first '_'.
std::string subject_id_from_path(const std::string& path);

/// Reads one trial; dispatches on the extension (.csv, .mot, .sto). Throws TrialFormatError.
Trial read_trial(const std::string& angles_path, const TrialReadOptions& options = {});
Trial read_trial_csv(const std::string& angles_path, const std::string& events_path,
                     const TrialReadOptions& options = {});
Trial read_opensim(const std::string& motion_path, const std::string& events_path,
                   const TrialReadOptions& options = {});
/// Events of a trial; `t_begin`/`t_end` give the valid time range (events outside are errors).
std::vector<EventMark> read_events_csv(const std::string& events_path, double t_begin, double t_end);

/// Writes `<dir>/<trial_name>.csv` and `<dir>/<trial_name>_events.csv` in the shared-data
/// format (degrees). Creates `dir` if needed. Throws std::runtime_error on I/O failure.
void write_trial_csv(const Trial& trial, const std::string& dir);

/// Result of loading one or more folders: every candidate file is either used or rejected
/// with its reason; nothing is skipped silently.
struct DatasetReport {
  struct Entry {
    std::string path;
    bool used = false;
    std::string reason;  ///< empty when used; otherwise the TrialFormatError text
  };
  std::vector<Entry> entries;
  std::size_t used() const;
  std::size_t rejected() const;
  /// Human-readable multi-line summary ("used 69 trials of 14 subjects, rejected 1: ...").
  std::string summary() const;
};

struct Dataset {
  std::vector<Trial> trials;  ///< sorted by subject id, then trial name
  DatasetReport report;
  std::vector<std::string> subjects() const;  ///< distinct subject ids, sorted
};

/// Loads every `*.csv` (except `*_events.csv`), `*.mot` and `*.sto` of each folder (not
/// recursive). Throws std::runtime_error when a folder does not exist or nothing usable is found.
Dataset load_dataset(const std::vector<std::string>& dirs, const TrialReadOptions& options = {});

}  // namespace gaitcast

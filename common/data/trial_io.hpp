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
///
/// What the readers guarantee (Trial's invariants) and how they get there:
/// - Cells are trimmed; blank lines are skipped; CRLF and a UTF-8 BOM are accepted; one
///   trailing comma per CSV line is tolerated. Anything else malformed is a TrialFormatError.
/// - Uniform time: the sampling interval is the mean over the whole column,
///   dt = (t_last - t_first) / (n - 1); every interval must be within
///   `uniform_time_tolerance * dt` of it, plus the print precision of the two time cells
///   (half a unit in the last digit, inferred from the most precise cells of the column:
///   6 significant digits put 29.9933 at +-5e-5 s). Trial::time_s then holds the uniform grid
///   t_first + i * dt, not the rounded file values; rate_hz = 1 / dt.
/// - Events: sorted by time (any order in the file is fine); an event may lie up to half a
///   sample interval outside [t_first, t_last] (times printed with fewer digits) and is then
///   clamped onto the range; further out is an error.
/// A trial is either fully valid or not returned: nothing is half-loaded.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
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
  /// OpenSim gait2354/gait2392 models define knee_angle negative in flexion (range -120..10
  /// deg); Rajagopal-type models and our CSV format use flexion positive. Set for the former.
  bool opensim_negate_knee = false;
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
/// Same, but events up to `slack_s` outside [t_begin, t_end] are accepted and clamped onto it.
std::vector<EventMark> read_events_csv(const std::string& events_path, double t_begin, double t_end,
                                       double slack_s);

/// In-memory forms of the readers: same checks and messages, `*_name` stands for the file in
/// messages and in Trial::path / events_path. Entry points for fuzzing and tests.
Trial parse_trial_csv(std::string_view angles_text, std::string_view events_text, const std::string& angles_name,
                      const std::string& events_name, const TrialReadOptions& options = {});
Trial parse_opensim(std::string_view motion_text, std::string_view events_text, const std::string& motion_name,
                    const std::string& events_name, const TrialReadOptions& options = {});
std::vector<EventMark> parse_events_csv(std::string_view text, const std::string& name, double t_begin,
                                        double t_end, double slack_s = 0.0);

/// Writes `<dir>/<trial_name>.csv` and `<dir>/<trial_name>_events.csv` in the shared-data
/// format (degrees). Creates `dir` if needed. Throws std::runtime_error on I/O failure and
/// std::invalid_argument on a trial that could not be read back (size mismatch, non-finite
/// value, empty or path-like trial_name). Each file is written to a temporary name and renamed,
/// so a failed write never leaves a truncated trial behind. Numbers are printed in the shortest
/// form that reads back to the same double.
void write_trial_csv(const Trial& trial, const std::string& dir);

/// Result of loading one or more folders: every candidate file is either used or rejected
/// with its reason; nothing is skipped silently.
struct DatasetReport {
  struct Entry {
    std::string path;
    bool used = false;
    std::string reason;  ///< empty when used; otherwise the TrialFormatError text
    /// An events/truth file belonging to a trial (used=false, reason says so); not a rejection.
    bool companion = false;
  };
  std::vector<Entry> entries;  ///< sorted by path
  std::size_t used() const;
  std::size_t rejected() const;  ///< not used and not a companion
  std::size_t companions() const;
  /// Human-readable multi-line summary ("used 69 trials of 14 subjects, rejected 1: ...").
  std::string summary() const;
};

struct Dataset {
  std::vector<Trial> trials;  ///< sorted by subject id, then trial name
  DatasetReport report;
  std::vector<std::string> subjects() const;  ///< distinct subject ids, sorted
};

/// Loads every `*.csv` (except the companions `*_events.csv` and `*_truth.csv`), `*.mot` and
/// `*.sto` of each folder (not recursive; extensions case-insensitive; other files are not
/// candidates). A file that fails is reported as rejected with its error and loading goes on; an
/// events file without a trial beside it is rejected too (its trial is probably lost). Throws
/// std::runtime_error when no folder is given, a folder does not exist, the same folder is given
/// twice, or nothing usable is found.
Dataset load_dataset(const std::vector<std::string>& dirs, const TrialReadOptions& options = {});

}  // namespace gaitcast

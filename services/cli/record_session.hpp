#pragma once
/// @file record_session.hpp
/// @brief Turns a stream of joint-state samples into trials in the training format.
///
/// What `gaitcast record` needs between DDS and write_trial_csv, kept free of DDS so it can be
/// tested alone. Training expects uniformly sampled, gap-free, finite angles (trial_io.hpp);
/// a live stream has none of these guarantees: best-effort samples get lost, encoders fault,
/// stamps jitter. So:
/// - samples whose stamp does not increase (duplicates, reordering) are dropped, as are samples
///   with a non-finite or invalid angle (counted by reason);
/// - a gap longer than max_gap_s (lost or dropped samples) ends the trial and the next sample
///   starts a new one: interpolating over a whole step would invent gait. Shorter gaps are
///   bridged by the linear interpolation below and counted;
/// - each trial is resampled by linear interpolation onto a uniform grid at rate_hz (or the
///   median rate of its stamps), starting at its first sample;
/// - trials are cut every max_trial_s (bounded memory, manageable files); trials shorter than
///   min_trial_s are discarded and counted.
/// Times in a trial are seconds since the session's first accepted sample (t0_stamp_ns), so
/// all trials of a session, and an events log on the source's clock, share one axis.
///
/// Thread: everything is called from the recorder's own thread (never a DDS callback).

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "data/trial.hpp"

namespace gaitcast::record {

/// One received joint-state sample (angles only: the training format has no velocities).
struct JointSample {
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = 0;  ///< source monotonic clock
  std::array<double, kChannels> angle_rad{};
  std::array<bool, kChannels> angle_valid{};
};

struct RecordSettings {
  std::string file_subject;   ///< subject part of the file names; no '_' (the subject separator)
  std::string session;        ///< trial name part, e.g. "rec20261213T072800"
  double rate_hz = 0.0;       ///< output rate, Hz; 0 = each trial's median stamp rate
  double max_gap_s = 0.05;    ///< s; longer gaps split the trial (5 samples at 100 Hz)
  double max_trial_s = 300.0; ///< s; longer trials are cut
  double min_trial_s = 1.0;   ///< s; shorter trials are discarded
};

/// Checks the settings; throws std::invalid_argument naming the bad one.
void validate(const RecordSettings& settings);

struct RecordCounters {
  std::uint64_t received = 0;        ///< samples given to add()
  std::uint64_t accepted = 0;        ///< used for trials (before discarding short ones)
  std::uint64_t not_increasing = 0;  ///< dropped: stamp not after the previous (dup/reordered)
  std::uint64_t invalid = 0;         ///< dropped: an angle flagged invalid or not finite
  std::uint64_t seq_missing = 0;     ///< sequence numbers never received (lost upstream)
  std::uint64_t interpolated = 0;    ///< grid rows computed across a missing/dropped sample
  std::uint64_t splits = 0;          ///< trials ended by a gap longer than max_gap_s
  std::uint64_t short_discarded = 0; ///< accepted samples in trials shorter than min_trial_s
  std::uint64_t trials = 0;          ///< trials handed to the sink
  std::uint64_t rows = 0;            ///< grid rows in those trials
};

class RecordSession {
 public:
  /// Receives each finished trial (its trial_name is "<file_subject>_<session>-NN", events
  /// empty) with the stamps of its first sample and of the session's first sample (its time 0).
  /// May throw: the exception propagates out of add()/finish().
  using TrialSink =
      std::function<void(Trial&& trial, std::int64_t first_stamp_ns, std::int64_t t0_stamp_ns)>;

  RecordSession(RecordSettings settings, TrialSink sink);

  void add(const JointSample& sample);
  /// Ends the current trial (call once at the end).
  void finish();

  const RecordCounters& counters() const { return counters_; }
  /// Stamp of the first accepted sample (time 0 of every trial), or -1 before it.
  std::int64_t t0_stamp_ns() const { return t0_ns_; }

 private:
  void close_segment();
  Trial resample();

  RecordSettings settings_;
  TrialSink sink_;
  RecordCounters counters_;
  std::int64_t t0_ns_ = -1;
  std::int64_t last_stamp_ns_ = 0;
  std::uint64_t last_seq_ = 0;
  bool have_last_ = false;
  int next_index_ = 1;
  std::vector<JointSample> segment_;
};

}  // namespace gaitcast::record

#pragma once
/// @file joint_source.hpp
/// @brief Where the encoder-bridge gets joint readings: one JointSource per subject.
///
/// Implementations: ReplaySource (trial files: shared-data CSV, OpenSim .mot/.sto),
/// SyntheticSource (common/data/synth.hpp). A hardware driver implements the same interface;
/// docs/encoder-driver.md says how.
///
/// Threading: the bridge's publishing thread is the only caller. read() is called once per
/// publish tick with tick = 0, 1, 2, ... (increasing by exactly one, also across ticks that
/// the bridge could not publish in time), at the configured rate, so a source can be driven
/// by the tick count rather than by the clock (deterministic replay).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "data/trial.hpp"

namespace gaitcast::bridge {

/// One reading, channel order of eq. (27): hip_l, knee_l, ankle_l, hip_r, knee_r, ankle_r.
struct RawReading {
  /// rad; NaN = not measured this tick (sensor fault, dropout).
  std::array<double, 6> angle_rad{};
  /// rad/s; used only when SourceInfo::has_velocity (NaN = not measured).
  std::array<double, 6> velocity_rad_s{};
};

struct SourceInfo {
  std::string subject_id;   ///< at most 32 characters of [A-Za-z0-9_.-]
  std::string description;  ///< for the start-up log, e.g. "replay cmu39_07.csv x1 loop"
  /// True: the source measures velocities itself (no differentiation, no delay). False: the
  /// bridge differentiates the angles causally (encoders give positions only).
  bool has_velocity = false;
};

/// A recording's gait events on the source's own time axis, for a simulated foot sensor.
struct RecordedEvents {
  std::vector<EventMark> marks;  ///< time_s: source seconds since tick 0 (at speed 1)
  double step_s = 0.0;           ///< source seconds per tick (speed / bridge rate)
  double loop_period_s = 0.0;    ///< the source repeats after this long; 0 = it does not loop
};

class JointSource {
 public:
  virtual ~JointSource() = default;
  virtual const SourceInfo& info() const = 0;
  /// The events recorded with these joint readings (replayed trials, synthetic walks);
  /// nullptr for a source without them (hardware: a foot sensor is its own EventSource).
  virtual const RecordedEvents* recorded_events() const { return nullptr; }
  /// The reading of tick `tick` of a stream sampled at the bridge's rate. Returns false once
  /// the source has no more data (end of a non-looping file); not called again after that.
  virtual bool read(std::uint64_t tick, RawReading& out) = 0;
};

}  // namespace gaitcast::bridge

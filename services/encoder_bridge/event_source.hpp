#pragma once
/// @file event_source.hpp
/// @brief Where the encoder-bridge gets a subject's gait events (foot switches, insoles, force
/// thresholds), published on gaitcast/sensed_events next to its joint readings.
///
/// Implementations: SimulatedFootSensor (a recording's events through the simulated sensor of
/// common/data/event_sensor_sim.hpp, the same simulation `gaitcast validate --event-sensor`
/// uses). A hardware driver implements the same interface; docs/encoder-driver.md says how.
///
/// Threading: the bridge's publishing thread is the only caller. poll() is called once per
/// publish tick, right after that subject's JointSource::read(tick), with the tick's
/// CLOCK_MONOTONIC time: the clock the subject's JointState stamps are on.

#include <cstdint>
#include <string>
#include <vector>

#include "vocabulary/gait_types.hpp"

namespace gaitcast::bridge {

/// One sensed event, stamped at the instant it happened (not when it was reported).
struct EventReport {
  std::int64_t stamp_ns = 0;  ///< CLOCK_MONOTONIC of the event itself, same clock as the JointState stamps
  Leg leg = Leg::Left;
  GaitEvent event = GaitEvent::IC;
  double confidence = 1.0;  ///< (0, 1]: the estimator divides the measurement variance by it
};

class EventSource {
 public:
  virtual ~EventSource() = default;
  /// SensedGaitEvent.source_id: at most 32 characters of [A-Za-z0-9_.-].
  virtual const std::string& source_id() const = 0;
  virtual const std::string& description() const = 0;  ///< for the start-up log
  /// Appends the reports that arrived by tick `tick` (at tick_mono_ns) and were not returned
  /// before, oldest arrival first. Never blocks.
  virtual void poll(std::uint64_t tick, std::int64_t tick_mono_ns, std::vector<EventReport>& out) = 0;
};

}  // namespace gaitcast::bridge

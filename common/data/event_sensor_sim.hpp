#pragma once
/// @file event_sensor_sim.hpp
/// @brief A simulated foot sensor (foot switch, insole, force threshold) made from a trial's
/// recorded events: the stream an exoskeleton's event sensor would deliver, strictly causal.
///
/// Each recorded event of a sensed kind is reported with probability 1 - miss; its stamp is the
/// recorded time plus a zero-mean error of standard deviation jitter_s (truncated at 3 sigma),
/// and the report arrives delay_s after the recorded time, never before its own stamp. False
/// reports (false_rate_hz per leg, of a random sensed kind) arrive at uniformly random times.

#include <cstdint>
#include <string>
#include <vector>

#include "data/trial.hpp"

namespace gaitcast {

struct EventSensorConfig {
  std::vector<GaitEvent> events;  ///< kinds reported; empty = no sensor
  double delay_s = 0.0;           ///< report latency after the true event
  double jitter_s = 0.0;          ///< standard deviation of the stamp error
  double miss = 0.0;              ///< probability that a true event is not reported
  double false_rate_hz = 0.0;     ///< false reports per second and leg
  std::uint64_t seed = 1;
  bool enabled() const { return !events.empty(); }
};
/// Throws std::invalid_argument naming the field (delay/jitter in [0, 1] s, miss in [0, 1),
/// false rate in [0, 10] Hz, kinds without repeats).
void validate(const EventSensorConfig& cfg);
/// "IC,TO" -> {IC, TO}; throws std::invalid_argument on an unknown or repeated kind.
std::vector<GaitEvent> parse_event_kinds(const std::string& text);
std::string to_string(const std::vector<GaitEvent>& kinds);  ///< "IC,TO"

struct SensedEvent {
  EventMark mark;          ///< the stamp the sensor reports (time_s), leg and kind
  double arrival_s = 0.0;  ///< when the report reaches the estimator (>= mark.time_s)
  bool spurious = false;   ///< a false report (not in the recording)
};

/// The sensor's reports over [t_begin, t_end] of a recording, sorted by arrival. `stream`
/// selects an independent random stream (e.g. the trial index), so runs are reproducible.
std::vector<SensedEvent> simulate_event_sensor(const std::vector<EventMark>& recorded, double t_begin,
                                               double t_end, const EventSensorConfig& cfg, std::uint64_t stream);

}  // namespace gaitcast

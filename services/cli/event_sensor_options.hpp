#pragma once
// The simulated foot sensor's command-line options (`--event-sensor IC,TO`, delay, jitter, miss,
// false rate, seed), shared by `gaitcast validate` and `gaitcast train` (whose G10/G14 calibration
// folds then run with the sensor, so the factors are those of the sensed case).
#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

#include "data/event_sensor_sim.hpp"

namespace gaitcast::cli {

struct EventSensorOptions {
  std::string events;  ///< "IC,TO"; empty = no sensor
  double delay_ms = 0.0, jitter_ms = 0.0, miss = 0.0, false_hz = 0.0;
  std::uint64_t seed = 1;
};

void add_event_sensor_options(CLI::App* sub, EventSensorOptions& o);
/// The sensor the options describe (no sensor without --event-sensor); throws
/// std::invalid_argument on an unknown kind or a value out of range.
EventSensorConfig event_sensor_config(const EventSensorOptions& o);

}  // namespace gaitcast::cli

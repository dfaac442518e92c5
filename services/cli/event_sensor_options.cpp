#include "event_sensor_options.hpp"

namespace gaitcast::cli {

void add_event_sensor_options(CLI::App* sub, EventSensorOptions& o) {
  sub->add_option("--event-sensor", o.events, "Simulated foot sensor from the trials' events, e.g. IC,TO (default: none)");
  sub->add_option("--event-sensor-delay-ms", o.delay_ms, "Foot sensor: report latency after the event, ms")
      ->check(CLI::Range(0.0, 1000.0))->capture_default_str();
  sub->add_option("--event-sensor-jitter-ms", o.jitter_ms, "Foot sensor: std of the stamp error, ms")
      ->check(CLI::Range(0.0, 1000.0))->capture_default_str();
  sub->add_option("--event-sensor-miss", o.miss, "Foot sensor: probability that an event is not reported")
      ->check(CLI::Range(0.0, 0.99))->capture_default_str();
  sub->add_option("--event-sensor-false-rate-hz", o.false_hz, "Foot sensor: false reports per second and leg")
      ->check(CLI::Range(0.0, 10.0))->capture_default_str();
  sub->add_option("--event-sensor-seed", o.seed, "Foot sensor: random seed")->capture_default_str();
}

EventSensorConfig event_sensor_config(const EventSensorOptions& o) {
  EventSensorConfig es;
  if (o.events.empty()) return es;
  es.events = parse_event_kinds(o.events);
  es.delay_s = o.delay_ms * 1e-3;
  es.jitter_s = o.jitter_ms * 1e-3;
  es.miss = o.miss;
  es.false_rate_hz = o.false_hz;
  es.seed = o.seed;
  validate(es);
  return es;
}

}  // namespace gaitcast::cli

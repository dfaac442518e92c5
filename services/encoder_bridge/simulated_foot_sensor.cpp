#include "encoder_bridge/simulated_foot_sensor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace gaitcast::bridge {

namespace {
// Loops are simulated this far ahead of the source time, more than any report delay (<= 1 s).
constexpr double kLookaheadS = 2.0;
}  // namespace

SimulatedFootSensor::SimulatedFootSensor(RecordedEvents recorded, const EventSensorConfig& config, double speed,
                                         double confidence, std::uint64_t stream, std::string source_id)
    : recorded_(std::move(recorded)),
      config_(config),
      speed_(speed),
      confidence_(confidence),
      stream_(stream),
      source_id_(std::move(source_id)) {
  validate(config_);
  if (!config_.enabled()) throw std::invalid_argument("simulated foot sensor: no event kinds");
  if (!(speed_ > 0.0) || !(recorded_.step_s > 0.0)) throw std::invalid_argument("simulated foot sensor: bad timing");
  if (!(confidence_ > 0.0 && confidence_ <= 1.0)) throw std::invalid_argument("simulated foot sensor: confidence not in (0, 1]");
  if (recorded_.marks.empty()) throw std::invalid_argument("simulated foot sensor: the source has no recorded events");
  char text[160];
  std::snprintf(text, sizeof text, "simulated foot sensor %s: delay %.0f ms, jitter %.0f ms, miss %.2f, false %.2f Hz",
                to_string(config_.events).c_str(), config_.delay_s * 1e3, config_.jitter_s * 1e3, config_.miss,
                config_.false_rate_hz);
  description_ = text;
}

void SimulatedFootSensor::prepare_loop() {
  const bool loops = recorded_.loop_period_s > 0.0;
  const double offset = loops ? static_cast<double>(next_loop_) * recorded_.loop_period_s : 0.0;
  const double end = loops ? recorded_.loop_period_s : recorded_.marks.back().time_s;
  // One random stream per (subject, loop): reproducible, and no two loops alike.
  std::vector<SensedEvent> reports = simulate_event_sensor(recorded_.marks, 0.0, end, config_, stream_ * 1'000'003u + next_loop_);
  for (SensedEvent& r : reports) {
    r.mark.time_s += offset;
    r.arrival_s += offset;
    pending_.push_back(r);
  }
  // The previous loop's last reports may arrive after this loop's first ones.
  std::stable_sort(pending_.begin(), pending_.end(),
                   [](const SensedEvent& a, const SensedEvent& b) { return a.arrival_s < b.arrival_s; });
  ++next_loop_;
  if (!loops) exhausted_ = true;
}

void SimulatedFootSensor::poll(std::uint64_t tick, std::int64_t tick_mono_ns, std::vector<EventReport>& out) {
  const double t = static_cast<double>(tick) * recorded_.step_s;  // source seconds since tick 0
  while (!exhausted_ && (recorded_.loop_period_s <= 0.0 ||
                         static_cast<double>(next_loop_) * recorded_.loop_period_s <= t + kLookaheadS)) {
    prepare_loop();
  }
  while (!pending_.empty() && pending_.front().arrival_s <= t) {
    const SensedEvent& r = pending_.front();
    EventReport report;
    // The sensor's stamp on the tick clock: source seconds run `speed` times faster.
    report.stamp_ns = tick_mono_ns - std::llround((t - r.mark.time_s) / speed_ * 1e9);
    report.leg = r.mark.leg;
    report.event = r.mark.event;
    report.confidence = confidence_;
    out.push_back(report);
    pending_.pop_front();
  }
}

}  // namespace gaitcast::bridge

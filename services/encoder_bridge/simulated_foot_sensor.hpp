#pragma once
/// @file simulated_foot_sensor.hpp
/// @brief A foot sensor made from a joint source's recorded events (trial `_events.csv`, or a
/// synthetic walk's exact events) through simulate_event_sensor (delay, jitter, miss, false
/// reports): what validation's --event-sensor feeds the estimator, here over DDS.
///
/// Each report is returned on the first tick at or after its arrival (the source's time,
/// tick * step_s) and stamped with the sensor's stamp mapped onto the tick clock, so it is as
/// causal as the validation's. A looping source repeats its events every loop period, each
/// loop with its own random stream (misses and false reports differ per loop).

#include <deque>
#include <memory>

#include "data/event_sensor_sim.hpp"
#include "encoder_bridge/event_source.hpp"
#include "encoder_bridge/joint_source.hpp"

namespace gaitcast::bridge {

class SimulatedFootSensor final : public EventSource {
 public:
  /// `speed`: source seconds per second (bridge.speed). `stream`: an independent random stream
  /// per subject. Throws std::invalid_argument for a bad sensor config or no events.
  SimulatedFootSensor(RecordedEvents recorded, const EventSensorConfig& config, double speed, double confidence,
                      std::uint64_t stream, std::string source_id);
  const std::string& source_id() const override { return source_id_; }
  const std::string& description() const override { return description_; }
  void poll(std::uint64_t tick, std::int64_t tick_mono_ns, std::vector<EventReport>& out) override;

 private:
  void prepare_loop();  // simulates the next loop's reports into pending_

  RecordedEvents recorded_;
  EventSensorConfig config_;
  double speed_, confidence_;
  std::uint64_t stream_;
  std::string source_id_, description_;
  std::deque<SensedEvent> pending_;  // sorted by arrival_s, source seconds since tick 0
  std::uint64_t next_loop_ = 0;
  bool exhausted_ = false;  // a non-looping source's only pass is prepared
};

}  // namespace gaitcast::bridge

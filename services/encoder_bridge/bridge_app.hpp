#pragma once
/// @file bridge_app.hpp
/// @brief gaitcast-encoder-bridge: publishes every subject's JointState at the configured
/// rate on an absolute CLOCK_MONOTONIC schedule (no drift), from one thread.
///
/// A tick that could not be published in time (the thread overslept by more than a period)
/// is still read and filtered, so the velocity filter sees every sample, but it is not
/// written: consumers see a seq gap, as they would for a sample lost on the bus. Counted as
/// dropped in ServiceStatus; latency = write time minus the tick's due time.

#include <memory>
#include <vector>

#include <gaitcastPubSubTypes.h>

#include "runtime/latency_stats.hpp"
#include "svc/service_main.hpp"
#include "runtime/stall_watchdog.hpp"
#include "svc/status_publisher.hpp"
#include "dds/writer.hpp"
#include "encoder_bridge/bridge_config.hpp"

namespace gaitcast::bridge {

class BridgeApp {
 public:
  BridgeApp(const BridgeConfig& config, svc::ServiceContext& ctx);
  /// Publishes until stop, duration_s or the end of every source. Returns the exit code.
  int run();

 private:
  void publish_status(std::size_t active);
  /// Writes the reports subject i's event source has for this tick (after its joint sample).
  void publish_events(std::size_t i, std::uint64_t tick, std::int64_t tick_mono_ns);

  const BridgeConfig& config_;
  svc::ServiceContext& ctx_;
  std::vector<std::unique_ptr<JointPipeline>> pipelines_;
  std::vector<bool> ended_;
  dds::ParticipantPtr participant_;
  std::unique_ptr<dds::Topic<msg::JointStatePubSubType>> topic_;
  std::unique_ptr<dds::Writer<msg::JointStatePubSubType>> writer_;
  // gaitcast/sensed_events, only when some subject has an event source.
  std::unique_ptr<dds::Topic<msg::SensedGaitEventPubSubType>> event_topic_;
  std::unique_ptr<dds::Writer<msg::SensedGaitEventPubSubType>> event_writer_;
  std::vector<EventReport> reports_;  // reused every tick
  msg::SensedGaitEvent event_sample_;
  std::unique_ptr<svc::StatusPublisher> status_;
  svc::ReasonCounters reasons_;  // the bridge rejects nothing; kept for the status format
  runtime::LatencyStats latency_;
  runtime::StallWatchdog watchdog_;  // slot 0: the publishing loop
  std::uint64_t published_ = 0, dropped_ = 0, write_failures_ = 0;
  std::uint64_t events_published_ = 0, event_write_failures_ = 0;
};

}  // namespace gaitcast::bridge

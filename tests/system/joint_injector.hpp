#pragma once
// Publishes JointStates into a running estimator from the test process: a good synthetic walk
// (the bridge's own pipeline) at 100 Hz with monotonic stamps, and whatever bad samples a test
// injects in between.

#include <cstdint>
#include <memory>
#include <string>

#include <gaitcastPubSubTypes.h>

#include "dds/writer.hpp"
#include "encoder_bridge/joint_pipeline.hpp"

namespace gaitcast::system_test {

class JointInjector {
 public:
  JointInjector(const dds::ParticipantPtr& participant, const std::string& subject = "synth01", std::uint64_t seed = 1);
  bool wait_for_estimator(std::chrono::milliseconds timeout) { return writer_.wait_for_readers(1, timeout); }

  /// The next good sample (not yet published); seq and stamp advance by one tick.
  msg::JointState next();
  /// Publishes `count` good samples at 100 Hz (sleeping between them).
  void publish_good(int count);
  /// Publishes `sample` as is (no pacing).
  void publish(const msg::JointState& sample);
  /// The last sample built by next().
  const msg::JointState& last() const { return last_; }
  std::int64_t period_ns() const { return 10'000'000; }

 private:
  dds::Topic<msg::JointStatePubSubType> topic_;
  dds::Writer<msg::JointStatePubSubType> writer_;
  std::unique_ptr<bridge::JointPipeline> pipeline_;
  std::string subject_;
  std::uint64_t tick_ = 0;
  std::int64_t t0_ns_;
  msg::JointState last_;
};

}  // namespace gaitcast::system_test

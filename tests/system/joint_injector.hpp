#pragma once
// Publishes JointStates into a running estimator from the test process: a good synthetic walk
// (the bridge's own pipeline) at 100 Hz with monotonic stamps, and whatever bad samples a test
// injects in between. A walk with other settings (a sudden speed change, a stop) can be given;
// its ground truth (phase, stride frequency) is kept, so recovery after a fault is measured
// against the truth.

#include <cstdint>
#include <memory>
#include <string>

#include <gaitcastPubSubTypes.h>

#include "data/synth.hpp"
#include "dds/writer.hpp"
#include "encoder_bridge/joint_pipeline.hpp"

namespace gaitcast::system_test {

class JointInjector {
 public:
  JointInjector(const dds::ParticipantPtr& participant, const std::string& subject = "synth01", std::uint64_t seed = 1);
  /// The walk of random_subject("synth01", seed) with these settings (rate 100 Hz, looped).
  JointInjector(const dds::ParticipantPtr& participant, const std::string& subject, std::uint64_t seed,
                const SynthConfig& walk);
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

  struct Truth {
    double s_l = 0, s_r = 0;  ///< unwrapped phases
    double v_hz = 0;          ///< true stride frequency (0 standing still)
  };
  /// Ground truth at a sample's stamp_ns (also a GaitState's); the walk is not looped here.
  Truth truth_at(std::int64_t stamp_ns) const;
  /// The walk time (s since its start) of a stamp.
  double walk_time(std::int64_t stamp_ns) const { return static_cast<double>(stamp_ns - t0_ns_) * 1e-9; }

 private:
  dds::Topic<msg::JointStatePubSubType> topic_;
  dds::Writer<msg::JointStatePubSubType> writer_;
  std::unique_ptr<bridge::JointPipeline> pipeline_;
  std::string subject_;
  std::uint64_t tick_ = 0;
  std::int64_t t0_ns_;
  msg::JointState last_;
  SynthTruth truth_;
};

}  // namespace gaitcast::system_test

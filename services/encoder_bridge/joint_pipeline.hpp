#pragma once
/// @file joint_pipeline.hpp
/// @brief One subject's path from a JointSource to a JointState sample.
///
/// Velocity filter delay (docs/services.md): a positions-only source goes through a causal
/// differentiator (CausalDifferentiator, 2nd-order Butterworth) whose output lags the joint by
/// its group delay d (~15–20 ms at 15 Hz). The bridge therefore stamps the sample at the
/// instant the velocity describes, stamp = tick time - d, and interpolates the angle to that
/// same instant from the recent raw readings; source_delay_ns = d says how much older than
/// the newest reading the sample is. Estimator and predictor then pair velocity, angle and
/// time consistently, and predictions start from stamp_ns. Sources with measured velocities
/// have d = 0.
///
/// After a reading is missing (NaN) the channel's filter restarts, and its velocity is marked
/// invalid until the filter has settled (about 4 d), so no start-up transient is published.
/// Not thread-safe: the bridge's publishing thread owns it.

#include <memory>
#include <vector>

#include <gaitcast.h>

#include "data/causal_differentiator.hpp"
#include "encoder_bridge/event_source.hpp"
#include "encoder_bridge/joint_source.hpp"

namespace gaitcast::bridge {

class JointPipeline {
 public:
  /// Throws std::invalid_argument when cutoff_hz is not below rate_hz / 2.
  JointPipeline(std::unique_ptr<JointSource> source, double rate_hz, double cutoff_hz);

  const SourceInfo& info() const { return source_->info(); }
  const JointSource& source() const { return *source_; }
  /// The subject's foot sensor (published on gaitcast/sensed_events); nullptr = none.
  void set_event_source(std::unique_ptr<EventSource> events) { events_ = std::move(events); }
  EventSource* event_source() const { return events_.get(); }
  /// Filter group delay, s (0 for velocity sources); stamp_ns = tick time - delay.
  double delay_s() const { return delay_s_; }
  std::int64_t delay_ns() const { return delay_ns_; }

  enum class Produced {
    kSample,    ///< `out` is ready to publish
    kWarmingUp, ///< start-up: the filters have not settled, nothing worth publishing yet
    kEnded,     ///< the source has no more data
  };
  /// Reads tick `tick` (measured at tick_mono_ns) and fills every member of `out` except
  /// publish_mono_ns. wall = mono + mono_to_wall_ns. seq = tick + 1, so ticks that are not
  /// published (warm-up, overruns) show as a gap to the consumers.
  Produced produce(std::uint64_t tick, std::int64_t tick_mono_ns, std::int64_t mono_to_wall_ns,
                   msg::JointState& out);

 private:
  std::unique_ptr<JointSource> source_;
  std::unique_ptr<EventSource> events_;
  double rate_hz_;
  double delay_s_ = 0.0;
  std::int64_t delay_ns_ = 0;
  double delay_samples_ = 0.0;  // d * rate
  int settle_ticks_ = 0;
  std::vector<CausalDifferentiator> diff_;  // per channel (empty for velocity sources)
  std::array<int, 6> settling_{};           // ticks left until the channel's velocity is valid
  // Ring of the last raw angles (newest at head_), to interpolate the angle at tick - d.
  std::vector<std::array<double, 6>> ring_;
  std::size_t head_ = 0;
  std::uint64_t ticks_seen_ = 0;
  RawReading reading_;
};

}  // namespace gaitcast::bridge

#pragma once
/// @file replay_source.hpp
/// @brief Replays a recorded trial at the bridge's rate, at real time or k times faster.
///
/// The trial's own rate need not match the bridge's: angles are resampled with a cubic
/// Hermite (Catmull-Rom) interpolant (TrialResampler, G60), which keeps the velocity
/// continuous for the differentiator. Speed k maps tick i to trial time i * k / rate, so velocities scale by k
/// (fast-forward for testing; the estimator's v bounds then apply to k / T).
/// Looping wraps the trial end to its start (the gait phase jumps there, like a real
/// discontinuity; the estimator re-locks). Positions only: the bridge differentiates.

#include <memory>

#include "data/trial_resampler.hpp"
#include "encoder_bridge/joint_source.hpp"

namespace gaitcast::bridge {

class ReplaySource final : public JointSource {
 public:
  /// Throws std::invalid_argument for a trial with fewer than 4 samples or bad rate/speed.
  ReplaySource(Trial trial, std::string subject_id, double rate_hz, double speed, bool loop);
  const SourceInfo& info() const override { return info_; }
  bool read(std::uint64_t tick, RawReading& out) override;
  const RecordedEvents* recorded_events() const override { return &events_; }

 private:
  TrialResampler trial_;
  SourceInfo info_;
  double step_s_;   ///< trial time per tick = speed / rate
  RecordedEvents events_;  // the trial's _events.csv, from its first sample
};

}  // namespace gaitcast::bridge

#pragma once
/// @file synthetic_source.hpp
/// @brief A synthetic virtual subject (common/data/synth.hpp), generated once at start-up at
/// the bridge's rate (divided by the speed factor) and played sample by sample, looping after
/// a whole number of strides.
///
/// velocity "differentiate" (default) publishes noisy angles only, like an encoder, and the
/// bridge differentiates them; "exact" also passes the generator's noise-free velocities
/// (no filter, no delay) — for checking the model path without the differentiator.

#include "data/synth.hpp"
#include "encoder_bridge/joint_source.hpp"

namespace gaitcast::bridge {

/// Where a looping walk should end: the first sample after the last whole number of strides
/// since sample 0 (by the unwrapped phase), so that playing it again from sample 0 continues
/// the gait phase. phase.size() when the walk is shorter than one stride.
Eigen::Index whole_strides_end(const Eigen::VectorXd& phase);

class SyntheticSource final : public JointSource {
 public:
  /// Throws std::invalid_argument on a bad subject/config (validate_synth_*).
  SyntheticSource(const SynthSubject& subject, const SynthConfig& config, bool exact_velocity, bool loop);
  const SourceInfo& info() const override { return info_; }
  bool read(std::uint64_t tick, RawReading& out) override;
  const RecordedEvents* recorded_events() const override { return &events_; }

 private:
  SourceInfo info_;
  ChannelMatrix angles_;    // NaN inside dropouts
  ChannelMatrix velocity_;  // only when exact (else empty)
  bool loop_;
  RecordedEvents events_;  // the walk's exact events (from its true phase), up to the loop cut
};

}  // namespace gaitcast::bridge

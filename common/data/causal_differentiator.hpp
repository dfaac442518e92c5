#pragma once
/// @file causal_differentiator.hpp
/// @brief Velocity from positions in real time (joint encoders, recorded angles replayed
/// online): a backward difference followed by a 2nd-order Butterworth low-pass (bilinear
/// transform, cutoff prewarped). Causal, so it lags: the group delay below the cutoff is about
/// sqrt(2) / (2 pi fc) + dt / 2 (15 ms at fc = 15 Hz, 500 Hz), which group_delay_s() reports
/// so a consumer can stamp the velocity at t - delay instead of t.
///
/// Default cutoff 15 Hz suits 100–500 Hz encoders on walking (joint-velocity content is below
/// ~8 Hz; quantization noise of a 500 Hz encoder is amplified by the difference and removed).

#include <array>

#include "vocabulary/gait_types.hpp"

namespace gaitcast {

class CausalDifferentiator {
 public:
  /// Throws std::invalid_argument unless 0 < cutoff_hz < rate_hz / 2.
  CausalDifferentiator(double rate_hz, double cutoff_hz = 15.0);
  void reset();
  /// One position sample (uniformly sampled); returns the filtered velocity. The first sample
  /// after reset() initializes the state and returns 0.
  double step(double position);
  double group_delay_s() const { return delay_s_; }
  double rate_hz() const { return rate_hz_; }

 private:
  double rate_hz_, delay_s_;
  double b0_, b1_, b2_, a1_, a2_;
  double s1_ = 0.0, s2_ = 0.0, prev_ = 0.0;
  bool started_ = false;
};

/// Six channels (eq. 27 order) sharing one design.
class CausalDifferentiator6 {
 public:
  CausalDifferentiator6(double rate_hz, double cutoff_hz = 15.0);
  void reset();
  /// Positions in, velocities out (arrays of kChannels).
  void step(const double* position, double* velocity);
  double group_delay_s() const { return ch_[0].group_delay_s(); }

 private:
  std::array<CausalDifferentiator, kChannels> ch_;
};

}  // namespace gaitcast

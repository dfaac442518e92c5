#pragma once
/// @file trial_truth.hpp
/// @brief What a recorded trial says is true, for scoring predictions against it: the true
/// events and phases (from the IC marks), the measured signals at any time (the zero-lag
/// kinematics used in training, paper §V "measured"), their ranges (Table III's unit) and the
/// warm-up stride.

#include <array>
#include <vector>

#include "data/preprocess.hpp"
#include "data/trial.hpp"
#include "validation/metrics.hpp"

namespace gaitcast::validation {

class TrialTruth {
 public:
  /// Computes the kinematics with `filter` (the training filter, so "measured" means the same
  /// as in training). Throws std::invalid_argument when the trial is too short to filter.
  TrialTruth(const Trial& trial, const FilterConfig& filter);

  const Trial& trial() const { return *trial_; }
  const Kinematics& kinematics() const { return kin_; }
  double t_begin() const { return t0_; }
  double t_end() const { return t1_; }

  /// Sorted IC times of one leg.
  const std::vector<double>& ic_times(Leg leg) const { return ic_[static_cast<std::size_t>(leg)]; }
  /// Complete IC -> IC strides, both legs.
  int strides() const;
  /// End of the warm-up: trial start + the duration of the first complete IC -> IC stride (the
  /// stride, of either leg, that starts first). Without one: trial start + `fallback_stride_s`.
  double warmup_end_s(double fallback_stride_s) const;

  /// Phase (fraction of a cycle, [0, 1)) interpolated linearly between the consecutive true ICs
  /// of `leg` around t; NaN outside the first..last IC.
  double true_phase(Leg leg, double t) const;
  /// Time from t to the next true IC of `leg` (> t); NaN when the trial has none.
  double true_time_to_next_ic(Leg leg, double t) const;

  /// Linear interpolation of a kinematic signal / of the raw recorded angle at time t (clamped
  /// to the trial).
  double measured(Signal s, int channel, double t) const;
  double raw_angle(int channel, double t) const;
  /// max - min of a signal over the trial, per channel (Table III's denominator).
  double range(Signal s, int channel) const {
    return range_[static_cast<std::size_t>(s)][static_cast<std::size_t>(channel)];
  }

 private:
  const ChannelMatrix& signal(Signal s) const;
  double interp(const ChannelMatrix& m, int channel, double t) const;

  const Trial* trial_;
  Kinematics kin_;
  double t0_ = 0, t1_ = 0;
  std::array<std::vector<double>, kLegs> ic_;
  std::array<std::array<double, kChannels>, kSignals> range_{};
};

}  // namespace gaitcast::validation

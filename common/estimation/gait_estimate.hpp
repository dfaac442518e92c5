#pragma once
/// @file gait_estimate.hpp
/// @brief What the estimator publishes every step: state, covariance, solver outcome,
/// conformance and flags.

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "estimation/estimator_config.hpp"
#include "estimation/measurement_model.hpp"
#include "estimation/sensed_events.hpp"

namespace gaitcast {

struct GaitEstimate {
  double t_s = 0.0;              ///< time of the newest sample this estimate includes
  EstimatorMode mode = EstimatorMode::WaitingForData;
  Eigen::VectorXd x;             ///< [v, s_l, s_l - s_r, x*] at t_s (s_l unwrapped)
  Eigen::MatrixXd P;             ///< covariance of x
  SolverStatus status = SolverStatus::NotRun;
  int evaluations = 0;           ///< objective evaluations this step
  double cost = 0.0;             ///< MHE cost at the solution (eq. 18)
  /// Conformance (paper §VI): normalized innovation squared of the newest sample against the
  /// prediction before it was used, and its average per degree of freedom over the last
  /// nis_window samples. About 1 per dof when measurements follow the model.
  double nis = 0.0;
  int nis_dof = 0;
  double nis_window_per_dof = 0.0;
  bool conforming = true;        ///< nis_window_per_dof below the divergence threshold
  /// Factor (>= 1) by which prediction variances are scaled: the slow baseline of the NIS per
  /// dof. Under a correctly scaled model it is 1; when a subject's innovations are c times
  /// larger than R predicts (the model's sigma^2 is the population's), P is c times too
  /// optimistic, and so is everything predicted from it (measured: 95 % intervals covered
  /// 40-60 % on held-out subjects without it). P itself stays the MHE's.
  double variance_scale = 1.0;
  bool reinitialized = false;    ///< the estimator restarted its start-up on this step
  bool diverged = false;         ///< ... because the measurements stopped conforming
  bool after_gap = false;        ///< a gap longer than 1.5 sample times preceded this sample
  /// Sensed events used since the subject started (paper §VI, docs/method.md G8).
  std::uint64_t sensed_events_used = 0;
  /// The subject's own event timing learned from sensed events, cycles added to s_ev (eq. 35;
  /// s_IC = 0), [leg][IC, FF, HO, TO] (docs/method.md G9); zero without sensors.
  std::array<std::array<double, kEvents>, kLegs> event_phase_offset{};
  /// The sensor-only timing of each leg (G11): last sensed events and sensed stride durations.
  std::array<SensedTiming, kLegs> sensed_timing{};
  std::uint64_t steps = 0;
  std::uint64_t reinitializations = 0;

  bool locked() const { return mode == EstimatorMode::Tracking; }
  double v() const { return x(kIdxV); }
  double s_l() const { return x(kIdxSl); }
  double s_r() const { return x(kIdxSl) - x(kIdxDs); }
  double stride_time_s() const { return 1.0 / x(kIdxV); }
  /// Gait phase of a leg counted from its (sensed) initial contact: s minus the leg's IC offset
  /// (G9), unwrapped like s. Equal to s without sensors.
  double phase_from_ic(Leg leg) const {
    return (leg == Leg::Left ? s_l() : s_r()) - event_phase_offset[static_cast<std::size_t>(leg)][0];
  }
  /// Standard deviation of s_r = s_l - ds from the covariance.
  double s_r_std() const {
    return std::sqrt(std::max(0.0, P(kIdxSl, kIdxSl) + P(kIdxDs, kIdxDs) - 2.0 * P(kIdxSl, kIdxDs)));
  }
  double std_of(int i) const { return std::sqrt(std::max(0.0, P(i, i))); }
};

}  // namespace gaitcast

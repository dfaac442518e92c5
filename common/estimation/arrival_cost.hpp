#pragma once
/// @file arrival_cost.hpp
/// @brief The MHE prior (x-bar_0, P_0) of eq. (18), (21), updated EKF-style as the window
/// slides (Rao, Rawlings & Lee 2001, the paper's ref. [38]): only the sample that leaves the
/// window enters the prior, so no measurement is counted twice.

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "estimation/estimator_config.hpp"
#include "estimation/measurement_model.hpp"

namespace gaitcast {

/// Process noise Q for an interval tau (eq. 26), in [v, s_l, ds, x*] coordinates, scaled from
/// the per-sample Table II values by tau / sample_time. Writes into Q (n x n).
void process_noise(const EstimatorConfig& cfg, double tau, Eigen::Ref<Eigen::MatrixXd> Q, double scale = 1.0);

/// Covariance propagation P <- F P F^T + Q for an interval tau, F = I + tau e_sl e_v^T (eq. 25).
void propagate_covariance(const EstimatorConfig& cfg, double tau, Eigen::Ref<Eigen::MatrixXd> P,
                          Eigen::Ref<Eigen::MatrixXd> scratch, double q_scale = 1.0);

class ArrivalCost {
 public:
  ArrivalCost(const MeasurementModel& mm, const EstimatorConfig& cfg);

  /// Starts from a prior belief at time t.
  void reset(double t, const Eigen::VectorXd& mean, const Eigen::MatrixXd& cov);

  double time() const { return t_; }
  /// Multiplies the process noise of v and s (adaptive inflation while measurements do not
  /// conform, e.g. after a sudden speed change); 1 = Table II values.
  void set_process_noise_scale(double s) { q_scale_ = s; }
  const Eigen::VectorXd& mean() const { return mean_; }
  const Eigen::MatrixXd& cov() const { return cov_; }

  /// Prior for the state at time t >= time(): propagated mean and covariance (no update).
  void prior_at(double t, Eigen::Ref<Eigen::VectorXd> mean, Eigen::Ref<Eigen::MatrixXd> cov);

  /// Absorbs the sample leaving the window: propagate to its time, then an EKF update
  /// linearized at the window's estimate `x_lin` of the state at that time (Joseph form).
  /// `meas_var` is R's diagonal value (v^2 sigma^2, eq. 30). The mean is clipped into bounds.
  void absorb(const VelocitySample& sample, const Eigen::Ref<const Eigen::VectorXd>& x_lin, double meas_var,
              const Eigen::VectorXd& lower, const Eigen::VectorXd& upper);

  /// Absorbs a scalar measurement y = a^T x + c (an event phase, §VI) with variance r, at the
  /// current time (no propagation).
  void absorb_scalar(const Eigen::Ref<const Eigen::RowVectorXd>& a, double residual, double r);

 private:
  const MeasurementModel& mm_;
  const EstimatorConfig& cfg_;
  int n_;
  double t_ = 0.0;
  double q_scale_ = 1.0;
  Eigen::VectorXd mean_, innov_, tmp_n_;
  Eigen::MatrixXd cov_, scratch_, C_, PCt_, S_, K_, Kt_, IKC_, tmp_nn_;
  Eigen::LDLT<Eigen::MatrixXd> S_ldlt_;
  Vector6 h_;
};

}  // namespace gaitcast

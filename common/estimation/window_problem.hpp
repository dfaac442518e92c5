#pragma once
/// @file window_problem.hpp
/// @brief The MHE cost (paper eq. 18) over one window, in the two formulations of
/// estimator_config.hpp (condensed: docs/method.md G2), with analytic gradients for SLSQP and Gauss–Newton Hessians for the
/// state covariance.
///
/// Times inside a window are relative: sample i has tau_i = t_i - t_ref, where t_ref is the
/// time of the decision state (condensed: the oldest sample; full: the arrival state x_0).

#include <Eigen/Core>
#include <vector>

#include "estimation/estimator_config.hpp"
#include "estimation/measurement_model.hpp"

namespace gaitcast {

/// Data shared by both formulations for one solve.
struct WindowData {
  const VelocitySample* samples = nullptr;  ///< contiguous, oldest first
  int count = 0;
  double t_ref = 0.0;           ///< time of the prior's state
  Eigen::VectorXd prior_mean;   ///< x-bar (n)
  Eigen::MatrixXd prior_info;   ///< P^-1 (n x n)
  double meas_weight = 1.0;     ///< R^-1 = 1 / (v^2 sigma^2), v fixed at the warm start (eq. 30)
};

/// Interface the NLopt callback calls; implementations must not allocate in cost().
class WindowProblem {
 public:
  virtual ~WindowProblem() = default;
  virtual int dim() const = 0;
  /// J(x) and, when grad != nullptr, dJ/dx.
  virtual double cost(const double* x, double* grad) = 0;
};

/// Condensed: decision variable x = state at data.t_ref (n = m + 3); sample i predicted by
/// h(Phi(tau_i) x). Cost = |x - x-bar|^2_{P^-1} + sum_i w |z_i - h(Phi(tau_i) x)|^2.
class CondensedProblem final : public WindowProblem {
 public:
  explicit CondensedProblem(const MeasurementModel& mm);
  void set_data(const WindowData* data) { data_ = data; }
  int dim() const override { return n_; }
  double cost(const double* x, double* grad) override;
  /// Gauss–Newton Hessian / 2: P^-1 + sum_i J_i^T w J_i at x (n x n, written to H).
  void gauss_newton(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::MatrixXd> H);

 private:
  const MeasurementModel& mm_;
  const WindowData* data_ = nullptr;
  int n_;
  Eigen::VectorXd diff_, grad_prior_;
  Eigen::MatrixXd J_;  // 6 x n scratch
};

/// Full (paper eq. 18–21): decision variables X = [x_0 .. x_K] (K = data.count) at times
/// t_ref, t_0 .. t_{K-1}; cost = |x_0 - x-bar|^2_{P^-1} + sum_i |x_{i+1} - F x_i|^2_{Q_i^-1}
/// + sum_i w |z_i - h(x_{i+1})|^2, with Q_i = Q * (t_{i} - t_{i-1}) / dt.
class FullProblem final : public WindowProblem {
 public:
  FullProblem(const MeasurementModel& mm, const EstimatorConfig& cfg, int max_samples);
  void set_data(const WindowData* data);
  int dim() const override { return n_ * (count_ + 1); }
  double cost(const double* x, double* grad) override;
  /// Gauss–Newton Hessian / 2 of the whole problem (dim x dim).
  void gauss_newton(const Eigen::Ref<const Eigen::VectorXd>& X, Eigen::Ref<Eigen::MatrixXd> H);

 private:
  /// Inverse process-noise diagonal (in [v, s_l, ds, x*] coordinates the s_l/ds block is
  /// not diagonal: Q_sl = q_s, Q_ds = 2 q_s, cov = q_s; we store its 2x2 inverse).
  void process_info(double tau, double& iv, Eigen::Matrix2d& is, double& ix) const;

  const MeasurementModel& mm_;
  const EstimatorConfig& cfg_;
  const WindowData* data_ = nullptr;
  int n_;
  int count_ = 0;
  Eigen::VectorXd diff_;
  Eigen::MatrixXd J_;
};

}  // namespace gaitcast

#pragma once
/// @file measurement_model.hpp
/// @brief The estimator's state layout and measurement model h(x) (paper eq. 27–30).
///
/// State (eq. 16), reparametrized so that eq. (24) becomes a plain bound:
///   x = [v, s_l, ds, x*],  ds = s_l - s_r,  n = m + 3.
/// Process model (eq. 25) in these coordinates: s_l += v dt; v, ds, x* constant.
/// Measurement (eq. 29): z = v [f_h(s_l) f_k(s_l) f_a(s_l) f_h(s_r) f_k(s_r) f_a(s_r)],
///   f_j(s) = H_j(s) x* + b_j(s);  R = v^2 sigma^2 I (eq. 30).
/// Jacobian: dh/dv = f(s), dh/ds_l = v f'(s), dh/d(ds) = -v f'(s_r) on the right leg,
///   dh/dx* = v H_j(s).

#include <Eigen/Core>
#include <cstdint>

#include "model/gait_model.hpp"

namespace gaitcast {

constexpr int kIdxV = 0;
constexpr int kIdxSl = 1;
constexpr int kIdxDs = 2;
constexpr int kIdxLatent = 3;
constexpr int state_size(int modes) { return modes + 3; }

using Vector6 = Eigen::Matrix<double, kChannels, 1>;
constexpr std::uint8_t kAllChannelsValid = 0x3f;

/// One measurement z_t (eq. 27): joint velocities (rad/s) at time t with a validity bit per
/// channel (bit c set = channel c usable).
struct VelocitySample {
  double t_s = 0.0;
  Vector6 z = Vector6::Zero();
  std::uint8_t valid = kAllChannelsValid;
};

/// Process model over an interval tau (eq. 25 / 32–34): only s_l moves, by v * tau.
inline void propagate_state(Eigen::Ref<Eigen::VectorXd> x, double tau) { x(kIdxSl) += x(kIdxV) * tau; }

/// Evaluates h(x) and its Jacobian. Holds only a reference to the shared model; no allocation.
class MeasurementModel {
 public:
  explicit MeasurementModel(const GaitModel& model) : model_(&model) {}
  const GaitModel& model() const { return *model_; }
  int state_dim() const { return state_size(model_->modes()); }

  /// Normalized velocity projections c_j = C_j [x*; 1] (2K each, eq. 13): with them,
  /// f_j(s) = phi(s) . c_j costs 2K flops per joint instead of 2K (m+1).
  struct Projection {
    double c[kJointsPerLeg][2 * kMaxHarmonics];
  };
  void project(const double* xstar, Projection& p) const;

  /// f_j(s) and f_j'(s) for the three joints of a leg at phase s, plus the basis values
  /// phi(s), phi'(s) (2K each) for Jacobians with respect to x*.
  void leg(double s, const Projection& p, double f[3], double fp[3], double* phi, double* dphi) const;

  /// h(x) for the full state (n). Also returns the projection used.
  void predict(const Eigen::Ref<const Eigen::VectorXd>& x, Vector6& h) const;
  /// h(x) and J = dh/dx (6 x n).
  void jacobian(const Eigen::Ref<const Eigen::VectorXd>& x, Vector6& h, Eigen::Ref<Eigen::MatrixXd> J) const;

 private:
  const GaitModel* model_;
};

}  // namespace gaitcast

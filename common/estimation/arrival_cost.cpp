#include "estimation/arrival_cost.hpp"

#include <algorithm>

namespace gaitcast {

void process_noise(const EstimatorConfig& cfg, double tau, Eigen::Ref<Eigen::MatrixXd> Q, double q_scale) {
  const double scale = std::max(tau, 0.0) / cfg.sample_time_s;
  Q.setZero();
  Q(kIdxV, kIdxV) = cfg.q_v * scale * q_scale;
  // s_l and s_r get independent noise q_s (eq. 26); ds = s_l - s_r then has 2 q_s and
  // covariance q_s with s_l.
  Q(kIdxSl, kIdxSl) = cfg.q_s * scale * q_scale;
  Q(kIdxSl, kIdxDs) = Q(kIdxDs, kIdxSl) = cfg.q_s * scale;
  Q(kIdxDs, kIdxDs) = cfg.q_s * scale * (1.0 + q_scale);
  for (Eigen::Index i = kIdxLatent; i < Q.rows(); ++i) Q(i, i) = cfg.q_x * scale;
}

void propagate_covariance(const EstimatorConfig& cfg, double tau, Eigen::Ref<Eigen::MatrixXd> P,
                          Eigen::Ref<Eigen::MatrixXd> scratch, double q_scale) {
  // F P F^T with F = I + tau e_sl e_v^T: row/column s_l gain tau times row/column v.
  P.row(kIdxSl) += tau * P.row(kIdxV);
  P.col(kIdxSl) += tau * P.col(kIdxV);
  process_noise(cfg, tau, scratch, q_scale);
  P += scratch;
}

ArrivalCost::ArrivalCost(const MeasurementModel& mm, const EstimatorConfig& cfg)
    : mm_(mm),
      cfg_(cfg),
      n_(mm.state_dim()),
      mean_(Eigen::VectorXd::Zero(n_)),
      innov_(kChannels),
      tmp_n_(n_),
      cov_(Eigen::MatrixXd::Identity(n_, n_)),
      scratch_(n_, n_),
      C_(kChannels, n_),
      PCt_(n_, kChannels),
      S_(kChannels, kChannels),
      K_(n_, kChannels),
      Kt_(kChannels, n_),
      IKC_(n_, n_),
      tmp_nn_(n_, n_),
      S_ldlt_(kChannels) {}

void ArrivalCost::reset(double t, const Eigen::VectorXd& mean, const Eigen::MatrixXd& cov) {
  t_ = t;
  mean_ = mean;
  cov_ = cov;
}

void ArrivalCost::prior_at(double t, Eigen::Ref<Eigen::VectorXd> mean, Eigen::Ref<Eigen::MatrixXd> cov) {
  const double tau = t - t_;
  mean = mean_;
  propagate_state(mean, tau);
  cov = cov_;
  propagate_covariance(cfg_, tau, cov, scratch_, q_scale_);
}

void ArrivalCost::absorb(const VelocitySample& sample, const Eigen::Ref<const Eigen::VectorXd>& x_lin,
                         double meas_var, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  // 1. propagate the prior to the sample's time.
  const double tau = sample.t_s - t_;
  propagate_state(mean_, tau);
  propagate_covariance(cfg_, tau, cov_, scratch_, q_scale_);
  t_ = sample.t_s;
  // 2. linearize h at the window's estimate: h(x) ~ h(x_lin) + C (x - x_lin).
  mm_.jacobian(x_lin, h_, C_);
  tmp_n_ = mean_ - x_lin;
  innov_.noalias() = sample.z - h_;
  innov_.noalias() -= C_ * tmp_n_;
  for (int ch = 0; ch < kChannels; ++ch) {
    if (!(sample.valid & (1u << ch))) {  // an invalid channel carries no information
      C_.row(ch).setZero();
      innov_(ch) = 0.0;
    }
  }
  // 3. Kalman gain and Joseph-form update, all into preallocated workspace.
  PCt_.noalias() = cov_ * C_.transpose();
  S_.noalias() = C_ * PCt_;
  S_.diagonal().array() += meas_var;
  S_ldlt_.compute(S_);
  Kt_ = S_ldlt_.solve(PCt_.transpose());  // K^T = S^-1 C P (S symmetric)
  K_ = Kt_.transpose();
  mean_.noalias() += K_ * innov_;
  IKC_.setIdentity();
  IKC_.noalias() -= K_ * C_;
  tmp_nn_.noalias() = IKC_ * cov_;
  cov_.noalias() = tmp_nn_ * IKC_.transpose();
  cov_.noalias() += meas_var * K_ * Kt_;
  tmp_nn_ = cov_.transpose();  // symmetrize without aliasing
  cov_ = 0.5 * (cov_ + tmp_nn_);
  mean_ = mean_.cwiseMax(lower).cwiseMin(upper);
}

void ArrivalCost::absorb_scalar(const Eigen::Ref<const Eigen::RowVectorXd>& a, double residual, double r) {
  tmp_n_.noalias() = cov_ * a.transpose();
  const double s = a.dot(tmp_n_) + r;
  mean_ += tmp_n_ * (residual / s);
  cov_.noalias() -= (tmp_n_ / s) * tmp_n_.transpose();
  tmp_nn_ = cov_.transpose();
  cov_ = 0.5 * (cov_ + tmp_nn_);
}

}  // namespace gaitcast

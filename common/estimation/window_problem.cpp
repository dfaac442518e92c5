#include "estimation/window_problem.hpp"

#include <Eigen/LU>
#include <array>

namespace gaitcast {
namespace {

/// Adds w * |z - h(x)|^2 of one sample to the cost and, when requested, its gradient with
/// respect to the *propagated* state (v, s_l, ds, and the per-joint basis accumulators g_j
/// from which the x* gradient follows as C_j^T g_j). `tau_v` is the chain-rule factor of the
/// propagation s_l(tau) = s_l + v tau (condensed); 0 for the full formulation.
struct SampleAccumulator {
  double dv = 0, dsl = 0, dds = 0;
  double g[kJointsPerLeg][2 * kMaxHarmonics];
};

double add_sample(const MeasurementModel& mm, const MeasurementModel::Projection& proj, const VelocitySample& smp,
                  double v, double sl, double ds, double w, double tau, SampleAccumulator* acc) {
  const int n2k = mm.model().basis().size();
  std::array<double, 2 * kMaxHarmonics> phi{}, dphi{};
  const double s[2] = {sl, sl - ds};
  double cost = 0.0;
  for (int leg = 0; leg < kLegs; ++leg) {
    double f[3], fp[3];
    mm.leg(s[leg], proj, f, fp, phi.data(), dphi.data());
    for (int j = 0; j < kJointsPerLeg; ++j) {
      const int ch = leg * kJointsPerLeg + j;
      if (!(smp.valid & (1u << ch))) continue;
      const double r = smp.z(ch) - v * f[j];  // eq. (20) residual e_m
      cost += w * r * r;
      if (!acc) continue;
      const double k = -2.0 * w * r;  // d(w r^2)/dh
      acc->dv += k * (f[j] + v * fp[j] * tau);
      acc->dsl += k * v * fp[j];
      if (leg == 1) acc->dds -= k * v * fp[j];
      const double kv = k * v;
      for (int i = 0; i < n2k; ++i) acc->g[j][i] += kv * phi[i];
    }
  }
  return cost;
}

void finish_latent_gradient(const MeasurementModel& mm, const SampleAccumulator& acc, double* grad_latent) {
  const int m = mm.model().modes();
  if (m == 0) return;
  const int n2k = mm.model().basis().size();
  const Eigen::MatrixXd& C = mm.model().joint_coefficients();
  Eigen::Map<Eigen::VectorXd> gx(grad_latent, m);
  for (int j = 0; j < kJointsPerLeg; ++j) {
    gx.noalias() += C.middleCols(j * (m + 1), m).transpose() * Eigen::Map<const Eigen::VectorXd>(acc.g[j], n2k);
  }
}

/// Rows of w-weighted J^T J for one sample at state x (already propagated); tau is the chain
/// factor for v (condensed). Adds to H (n x n) at offset `off`.
void add_gn_sample(const MeasurementModel& mm, const VelocitySample& smp, const Eigen::VectorXd& xs, double tau,
                   double w, Eigen::MatrixXd& J, Eigen::Ref<Eigen::MatrixXd> H) {
  Vector6 h;
  mm.jacobian(xs, h, J);
  // Condensed chain rule: d s_l(tau)/dv = tau.
  if (tau != 0.0) J.col(kIdxV) += tau * J.col(kIdxSl);
  for (int ch = 0; ch < kChannels; ++ch)
    if (!(smp.valid & (1u << ch))) J.row(ch).setZero();
  H.noalias() += w * J.transpose() * J;
}

}  // namespace

CondensedProblem::CondensedProblem(const MeasurementModel& mm)
    : mm_(mm), n_(mm.state_dim()), diff_(n_), grad_prior_(n_), J_(kChannels, n_) {}

double CondensedProblem::cost(const double* x, double* grad) {
  const WindowData& d = *data_;
  const Eigen::Map<const Eigen::VectorXd> xv(x, n_);
  diff_ = xv - d.prior_mean;
  grad_prior_.noalias() = d.prior_info * diff_;
  double J = diff_.dot(grad_prior_);  // arrival cost mu_0^T P0^-1 mu_0 (eq. 18, 21)
  MeasurementModel::Projection proj;
  mm_.project(x + kIdxLatent, proj);
  SampleAccumulator acc{};
  const double v = x[kIdxV], sl = x[kIdxSl], ds = x[kIdxDs];
  for (int i = 0; i < d.count; ++i) {
    const double tau = d.samples[i].t_s - d.t_ref;
    J += add_sample(mm_, proj, d.samples[i], v, sl + v * tau, ds, d.meas_weight, tau, grad ? &acc : nullptr);
  }
  if (grad) {
    Eigen::Map<Eigen::VectorXd> g(grad, n_);
    g = 2.0 * grad_prior_;
    g(kIdxV) += acc.dv;
    g(kIdxSl) += acc.dsl;
    g(kIdxDs) += acc.dds;
    finish_latent_gradient(mm_, acc, grad + kIdxLatent);
  }
  return J;
}

void CondensedProblem::gauss_newton(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::MatrixXd> H) {
  const WindowData& d = *data_;
  H = d.prior_info;
  for (int i = 0; i < d.count; ++i) {
    const double tau = d.samples[i].t_s - d.t_ref;
    diff_ = x;
    diff_(kIdxSl) += x(kIdxV) * tau;
    add_gn_sample(mm_, d.samples[i], diff_, tau, d.meas_weight, J_, H);
  }
}

FullProblem::FullProblem(const MeasurementModel& mm, const EstimatorConfig& cfg, int max_samples)
    : mm_(mm), cfg_(cfg), n_(mm.state_dim()), diff_(mm.state_dim()), J_(kChannels, mm.state_dim()) {
  (void)max_samples;
}

void FullProblem::set_data(const WindowData* data) {
  data_ = data;
  count_ = data->count;
}

void FullProblem::process_info(double tau, double& iv, Eigen::Matrix2d& is, double& ix) const {
  const double scale = std::max(tau, 1e-6) / cfg_.sample_time_s;
  iv = 1.0 / (cfg_.q_v * scale);
  // (s_l, ds) = (s_l, s_l - s_r) with independent noise q_s on s_l and s_r.
  Eigen::Matrix2d Q;
  Q << cfg_.q_s, cfg_.q_s, cfg_.q_s, 2.0 * cfg_.q_s;
  is = (Q * scale).inverse();
  ix = 1.0 / (cfg_.q_x * scale);
}

double FullProblem::cost(const double* X, double* grad) {
  const WindowData& d = *data_;
  const int n = n_, m = mm_.model().modes();
  const Eigen::Map<const Eigen::VectorXd> x0(X, n);
  diff_ = x0 - d.prior_mean;
  double J = diff_.dot(d.prior_info * diff_);
  if (grad) {
    Eigen::Map<Eigen::VectorXd>(grad, n * (count_ + 1)).setZero();
    Eigen::Map<Eigen::VectorXd>(grad, n).noalias() = 2.0 * d.prior_info * diff_;
  }
  double t_prev = d.t_ref;
  for (int i = 0; i < count_; ++i) {
    const double* xp = X + i * n;   // x_i
    const double* xc = X + (i + 1) * n;  // x_{i+1}, the state of sample i
    const double tau = d.samples[i].t_s - t_prev;
    t_prev = d.samples[i].t_s;
    // Process residual e_p = x_{i+1} - F x_i (eq. 19, 25).
    double iv, ix;
    Eigen::Matrix2d is;
    process_info(tau, iv, is, ix);
    const double ev = xc[kIdxV] - xp[kIdxV];
    const Eigen::Vector2d es(xc[kIdxSl] - xp[kIdxSl] - tau * xp[kIdxV], xc[kIdxDs] - xp[kIdxDs]);
    const Eigen::Vector2d ises = is * es;
    J += iv * ev * ev + es.dot(ises);
    double ex2 = 0.0;
    for (int k = 0; k < m; ++k) {
      const double e = xc[kIdxLatent + k] - xp[kIdxLatent + k];
      ex2 += e * e;
      if (grad) {
        grad[(i + 1) * n + kIdxLatent + k] += 2.0 * ix * e;
        grad[i * n + kIdxLatent + k] -= 2.0 * ix * e;
      }
    }
    J += ix * ex2;
    if (grad) {
      double* gc = grad + (i + 1) * n;
      double* gp = grad + i * n;
      gc[kIdxV] += 2.0 * iv * ev;
      gp[kIdxV] -= 2.0 * iv * ev;
      gc[kIdxSl] += 2.0 * ises(0);
      gc[kIdxDs] += 2.0 * ises(1);
      gp[kIdxSl] -= 2.0 * ises(0);
      gp[kIdxDs] -= 2.0 * ises(1);
      gp[kIdxV] -= 2.0 * tau * ises(0);
    }
    // Measurement residual of sample i at x_{i+1} (eq. 20).
    MeasurementModel::Projection proj;
    mm_.project(xc + kIdxLatent, proj);
    SampleAccumulator acc{};
    J += add_sample(mm_, proj, d.samples[i], xc[kIdxV], xc[kIdxSl], xc[kIdxDs], d.meas_weight, 0.0,
                    grad ? &acc : nullptr);
    if (grad) {
      double* gc = grad + (i + 1) * n;
      gc[kIdxV] += acc.dv;
      gc[kIdxSl] += acc.dsl;
      gc[kIdxDs] += acc.dds;
      finish_latent_gradient(mm_, acc, gc + kIdxLatent);
    }
  }
  return J;
}

void FullProblem::gauss_newton(const Eigen::Ref<const Eigen::VectorXd>& X, Eigen::Ref<Eigen::MatrixXd> H) {
  const WindowData& d = *data_;
  const int n = n_, m = mm_.model().modes();
  H.setZero();
  H.topLeftCorner(n, n) = d.prior_info;
  double t_prev = d.t_ref;
  for (int i = 0; i < count_; ++i) {
    const double tau = d.samples[i].t_s - t_prev;
    t_prev = d.samples[i].t_s;
    double iv, ix;
    Eigen::Matrix2d is;
    process_info(tau, iv, is, ix);
    // Linear process residual e = A x_{i+1} - B x_i: J^T Q^-1 J blocks.
    Eigen::MatrixXd Qi = Eigen::MatrixXd::Zero(n, n);
    Qi(kIdxV, kIdxV) = iv;
    Qi.block<2, 2>(kIdxSl, kIdxSl) = is;
    for (int k = 0; k < m; ++k) Qi(kIdxLatent + k, kIdxLatent + k) = ix;
    Eigen::MatrixXd F = Eigen::MatrixXd::Identity(n, n);
    F(kIdxSl, kIdxV) = tau;
    H.block(i * n, i * n, n, n) += F.transpose() * Qi * F;
    H.block((i + 1) * n, (i + 1) * n, n, n) += Qi;
    H.block((i + 1) * n, i * n, n, n) -= Qi * F;
    H.block(i * n, (i + 1) * n, n, n) -= F.transpose() * Qi;
    diff_ = X.segment((i + 1) * n, n);
    add_gn_sample(mm_, d.samples[i], diff_, 0.0, d.meas_weight, J_, H.block((i + 1) * n, (i + 1) * n, n, n));
  }
}

}  // namespace gaitcast

// The normalized innovation squared of each new sample against the prediction from the
// previous estimate (paper §VI); what follows from it is the ConformanceMonitor's (G5, G6).
#include "estimation/estimator.hpp"

namespace gaitcast {

void GaitEstimator::update_conformance(const VelocitySample& s) {
  if (est_.mode != EstimatorMode::Tracking) return;
  NisWorkspace& w = nis_ws_;
  const double tau = s.t_s - est_.t_s;
  w.x_pred = est_.x;
  propagate_state(w.x_pred, tau);
  w.P_pred = est_.P;
  propagate_covariance(cfg_, tau, w.P_pred, scratch_);
  mm_.jacobian(w.x_pred, w.z_pred, w.C);
  w.innovation = s.z - w.z_pred;
  int dof = 0;
  for (int ch = 0; ch < kChannels; ++ch) {
    if (s.valid & (1u << ch)) {
      ++dof;
    } else {
      w.C.row(ch).setZero();
      w.innovation(ch) = 0.0;
    }
  }
  w.PCt.noalias() = w.P_pred * w.C.transpose();
  w.S.noalias() = w.C * w.PCt;
  w.S.diagonal().array() += measurement_variance(w.x_pred(kIdxV));
  w.S_ldlt.compute(w.S);
  w.S_inv_innovation = w.S_ldlt.solve(w.innovation);
  const double nis = w.innovation.dot(w.S_inv_innovation);
  est_.nis = nis;
  est_.nis_dof = dof;

  const ConformanceVerdict verdict = conformance_.update(nis, dof, tau);
  est_.nis_window_per_dof = verdict.nis_window_per_dof;
  est_.conforming = verdict.conforming;
  est_.variance_scale = verdict.variance_scale;
  arrival_.set_process_noise_scale(verdict.adapting ? cfg_.adapt_q_factor : 1.0);
  if (verdict.diverged) {
    pending_reinit_ = true;
    pending_diverged_ = true;
  }
}

}  // namespace gaitcast

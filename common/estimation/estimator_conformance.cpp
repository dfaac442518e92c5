// The conformance check of each new sample (NIS against the prediction from the previous
// estimate), the subject's own NIS level (variance_scale) and the adaptive process noise; see
// GaitEstimate::nis_window_per_dof and EstimatorConfig (adapt_*, divergence_*).
#include <algorithm>
#include <cmath>

#include "estimation/estimator.hpp"

namespace gaitcast {

void GaitEstimator::update_conformance(const VelocitySample& s) {
  if (est_.mode != EstimatorMode::Tracking) return;
  // Innovation of the new sample against the prediction from the previous estimate.
  const double tau = s.t_s - est_.t_s;
  xpred_ = est_.x;
  propagate_state(xpred_, tau);
  Pcur_ = est_.P;
  propagate_covariance(cfg_, tau, Pcur_, scratch_);
  mm_.jacobian(xpred_, hpred_, Cnis_);
  innov_ = s.z - hpred_;
  int dof = 0;
  for (int ch = 0; ch < kChannels; ++ch) {
    if (s.valid & (1u << ch)) {
      ++dof;
    } else {
      Cnis_.row(ch).setZero();
      innov_(ch) = 0.0;
    }
  }
  PCt_.noalias() = Pcur_ * Cnis_.transpose();
  Snis_.noalias() = Cnis_ * PCt_;
  Snis_.diagonal().array() += measurement_variance(xpred_(kIdxV));
  S_ldlt_.compute(Snis_);
  nis_tmp_ = S_ldlt_.solve(innov_);
  const double nis = innov_.dot(nis_tmp_);
  est_.nis = nis;
  est_.nis_dof = dof;
  const auto k = static_cast<std::size_t>(nis_pos_);
  nis_ring_[k] = nis;
  dof_ring_[k] = dof;
  nis_pos_ = (nis_pos_ + 1) % cfg_.nis_window;
  nis_count_ = std::min(nis_count_ + 1, cfg_.nis_window);
  double sum = 0.0;
  int dofs = 0;
  for (int i = 0; i < nis_count_; ++i) {
    sum += nis_ring_[static_cast<std::size_t>(i)];
    dofs += dof_ring_[static_cast<std::size_t>(i)];
  }
  est_.nis_window_per_dof = dofs > 0 ? sum / dofs : 0.0;
  // Against the subject's own level, capped (EstimatorConfig::divergence_ratio); the level
  // learns from full, conforming windows only.
  const double limit = cfg_.divergence_nis_per_dof;
  est_.conforming = est_.nis_window_per_dof <= std::max(limit, cfg_.divergence_ratio * std::min(fit_level_, limit));
  if (est_.conforming && nis_count_ == cfg_.nis_window) {
    if (fit_level_ <= 0.0) {
      fit_level_ = std::min(est_.nis_window_per_dof, limit / cfg_.divergence_ratio);
    } else {
      fit_level_ += std::min(1.0, std::max(tau, 0.0) / cfg_.adapt_baseline_s) * (est_.nis_window_per_dof - fit_level_);
    }
  }
  // Adaptive process noise against the subject's own NIS level (see EstimatorConfig).
  const double nisw = est_.nis_window_per_dof;
  if (nis_count_ == cfg_.nis_window && nis_baseline_ <= 0.0) nis_baseline_ = nisw;  // first full window
  bool adapting = nis_baseline_ > 0.0 && nisw > cfg_.adapt_nis_per_dof && nisw > cfg_.adapt_ratio * nis_baseline_;
  adapting_s_ = adapting ? adapting_s_ + std::max(tau, 0.0) : 0.0;
  if (adapting && adapting_s_ > cfg_.adapt_max_s) {
    // Still high after adapt_max_s: the new level is the baseline (see EstimatorConfig::adapt_max_s).
    nis_baseline_ = nisw;
    adapting_s_ = 0.0;
    adapting = false;
  }
  if (nis_baseline_ > 0.0 && !adapting) {
    const double alpha = std::min(1.0, std::max(tau, 0.0) / cfg_.adapt_baseline_s);
    nis_baseline_ += alpha * (nisw - nis_baseline_);
  }
  arrival_.set_process_noise_scale(adapting ? cfg_.adapt_q_factor : 1.0);
  est_.variance_scale = std::clamp(nis_baseline_ > 0.0 ? nis_baseline_ : nisw, 1.0, cfg_.max_variance_scale);
  nonconforming_steps_ = est_.conforming ? 0 : nonconforming_steps_ + 1;
  if (nonconforming_steps_ >= cfg_.divergence_steps) {
    pending_reinit_ = true;
    pending_diverged_ = true;
  }
}

}  // namespace gaitcast

// Start-up of the estimator without prior knowledge of the phase (docs/method.md G4):
// grid search over (s_l, v) with the mean gait, refinement of the best candidates by SLSQP on
// the whole start-up buffer, then the arrival cost from the samples before the first window
// and a normal MHE solve on that window, so every sample counts exactly once.
#include <algorithm>
#include <array>
#include <cmath>

#include "estimation/estimator.hpp"

namespace gaitcast {

double GaitEstimator::grid_cost(double s0, double v, double ds) const {
  // Mean gait (x* = 0), weighted by R^-1 = 1/(v^2 sigma^2) as in eq. (18), (30).
  const double w = 1.0 / measurement_variance(v);
  const double t0 = init_buffer_.front().t_s;
  std::array<double, 2 * kMaxHarmonics> phi{}, dphi{};
  double cost = 0.0;
  for (const VelocitySample& smp : init_buffer_) {
    const double sl = s0 + v * (smp.t_s - t0);
    const double s[2] = {sl, sl - ds};
    for (int leg = 0; leg < kLegs; ++leg) {
      double f[3], fp[3];
      mm_.leg(s[leg], mean_projection_, f, fp, phi.data(), dphi.data());
      for (int j = 0; j < kJointsPerLeg; ++j) {
        const int ch = leg * kJointsPerLeg + j;
        if (!(smp.valid & (1u << ch))) continue;
        const double r = smp.z(ch) - v * f[j];
        cost += w * r * r;
      }
    }
  }
  return cost;
}

void GaitEstimator::initialize_from_buffer() {
  // Is the subject walking at all? Standing still fits the model badly and must not lock on.
  double ss = 0.0;
  int count = 0;
  for (const VelocitySample& smp : init_buffer_)
    for (int ch = 0; ch < kChannels; ++ch)
      if (smp.valid & (1u << ch)) {
        ss += smp.z(ch) * smp.z(ch);
        ++count;
      }
  const double rms = count > 0 ? std::sqrt(ss / count) : 0.0;
  if (rms < cfg_.walking_rms_fraction * model_velocity_rms_) {
    est_.mode = EstimatorMode::NotWalking;
    return;
  }

  // Grid over phase and speed (v within the training range, inside the bounds).
  const auto& st = model_->stats();
  const double v_lo = std::clamp(0.9 / st.stride_time_max_s, lower_(kIdxV), cfg_.v_max);
  const double v_hi = std::clamp(1.1 / st.stride_time_min_s, v_lo, cfg_.v_max);
  const double ds0 = std::clamp(st.phase_offset_mean, cfg_.ds_min, cfg_.ds_max);
  struct Candidate {
    double cost, s0, v;
  };
  constexpr int kMaxCandidates = 16;
  std::array<Candidate, kMaxCandidates> best{};
  const int keep = std::min(cfg_.init_candidates, kMaxCandidates);
  int have = 0;
  for (int iv = 0; iv < cfg_.init_speed_grid; ++iv) {
    const double v = cfg_.init_speed_grid == 1 ? 0.5 * (v_lo + v_hi)
                                               : v_lo + (v_hi - v_lo) * iv / (cfg_.init_speed_grid - 1);
    for (int ip = 0; ip < cfg_.init_phase_grid; ++ip) {
      const double s0 = static_cast<double>(ip) / cfg_.init_phase_grid;
      const Candidate c{grid_cost(s0, v, ds0), s0, v};
      // Insert into the sorted top-k list.
      int pos = std::min(have, keep);
      while (pos > 0 && best[static_cast<std::size_t>(pos - 1)].cost > c.cost) {
        if (pos < keep) best[static_cast<std::size_t>(pos)] = best[static_cast<std::size_t>(pos - 1)];
        --pos;
      }
      if (pos < keep) {
        best[static_cast<std::size_t>(pos)] = c;
        have = std::min(have + 1, keep);
      }
    }
  }

  // Refine each candidate on the whole buffer: weak prior on v, s_l; the symmetry prior on
  // ds; the PPCA prior x* ~ N(0, I) (eq. 7).
  const int m = model_->modes();
  wd_.samples = init_buffer_.data();
  wd_.count = static_cast<int>(init_buffer_.size());
  wd_.t_ref = init_buffer_.front().t_s;
  wd_.prior_info.setZero();
  wd_.prior_info(kIdxV, kIdxV) = 1e-4;
  wd_.prior_info(kIdxSl, kIdxSl) = 1e-4;
  wd_.prior_info(kIdxDs, kIdxDs) = 1.0 / (cfg_.init_sigma_ds * cfg_.init_sigma_ds);
  for (int i = 0; i < m; ++i) wd_.prior_info(kIdxLatent + i, kIdxLatent + i) = 1.0;
  condensed_.set_data(&wd_);
  solver_.set_max_evaluations(4 * cfg_.max_evaluations);
  double best_cost = HUGE_VAL;
  Eigen::VectorXd& x = xpred_;  // workspace
  for (int c = 0; c < have; ++c) {
    const Candidate& cand = best[static_cast<std::size_t>(c)];
    wd_.prior_mean.setZero();
    wd_.prior_mean(kIdxV) = cand.v;
    wd_.prior_mean(kIdxSl) = cand.s0;
    wd_.prior_mean(kIdxDs) = ds0;
    wd_.meas_weight = 1.0 / measurement_variance(cand.v);
    x = wd_.prior_mean;
    condensed_.gauss_newton(x, H_);
    solver_.set_scaling((2.0 * H_.diagonal()).cwiseSqrt());  // the cost's Hessian is 2 H
    const SolveResult r = solver_.solve(condensed_, x);
    // Candidates were solved with their own R = v^2 sigma^2; compare them at their solutions'
    // own v so the weights agree with eq. (30).
    wd_.meas_weight = 1.0 / measurement_variance(x(kIdxV));
    const double c_at_solution = std::isfinite(r.cost) ? condensed_.cost(x.data(), nullptr) : HUGE_VAL;
    if (c_at_solution < best_cost) {
      best_cost = c_at_solution;
      xhat_ = x;
    }
  }
  solver_.set_max_evaluations(cfg_.max_evaluations);
  if (!std::isfinite(best_cost)) {  // nothing usable; try again with the next sample
    est_.mode = EstimatorMode::Initializing;
    return;
  }

  // Arrival cost without a replay: the posterior of the state given the samples that precede
  // the first window is the same condensed problem on those samples (the refinement's prior
  // included), so solve it once more, warm-started, and take the Gauss–Newton covariance. The
  // remaining N samples form the window. (Replaying the buffer through the MHE gives the same
  // belief but cost 60 solves, ~9 ms, in one step.)
  const int total = static_cast<int>(init_buffer_.size());
  const int in_window = std::min(cfg_.window, total - 1);
  const int head = total - in_window;
  wd_.count = head;
  wd_.meas_weight = 1.0 / measurement_variance(xhat_(kIdxV));
  condensed_.gauss_newton(xhat_, H_);
  solver_.set_scaling((2.0 * H_.diagonal()).cwiseSqrt());
  solver_.set_max_evaluations(4 * cfg_.max_evaluations);
  solver_.solve(condensed_, xhat_);
  solver_.set_max_evaluations(cfg_.max_evaluations);
  condensed_.gauss_newton(xhat_, H_);
  H_ldlt_.compute(H_);
  P_ref_ = H_ldlt_.solve(I_n_);
  // Propagate from the buffer's start to the last sample before the window.
  const double t_a = init_buffer_[static_cast<std::size_t>(head - 1)].t_s;
  const double tau = t_a - wd_.t_ref;
  Eigen::VectorXd& mean = xpred_;  // workspace (n)
  mean = xhat_;
  propagate_state(mean, tau);
  propagate_covariance(cfg_, tau, P_ref_, scratch_);
  arrival_.reset(t_a, mean, P_ref_);

  // The first window: the buffer's last samples, warm-started at its oldest sample.
  window_.assign(init_buffer_.begin() + head, init_buffer_.end());
  xhat_ = mean;
  propagate_state(xhat_, window_.front().t_s - t_a);
  have_solution_ = true;
  have_scaling_ = false;
  if (cfg_.formulation == MheFormulation::Full) have_solution_ = false;  // Xhat_ from the arrival mean
  solve_window();
  publish_current(window_.back().t_s);
  conformance_.restart_window();
  est_.conforming = true;
  fuse_held_events();
}

}  // namespace gaitcast

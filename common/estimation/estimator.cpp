#include "estimation/estimator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gaitcast {

const char* to_string(SampleVerdict v) {
  switch (v) {
    case SampleVerdict::Accepted: return "accepted";
    case SampleVerdict::NonFinite: return "non_finite";
    case SampleVerdict::TimeNotIncreasing: return "time_not_increasing";
    case SampleVerdict::NoValidChannel: return "no_valid_channel";
  }
  return "unknown";
}

namespace {
constexpr int kMaxSolverFailures = 5;  // consecutive failed solves before re-initializing

std::shared_ptr<const GaitModel> require_model(std::shared_ptr<const GaitModel> m) {
  if (!m) throw std::invalid_argument("GaitEstimator: null model");
  return m;
}
const EstimatorConfig& require_valid(const EstimatorConfig& c) {
  validate(c);
  return c;
}
}  // namespace

GaitEstimator::GaitEstimator(std::shared_ptr<const GaitModel> model, const EstimatorConfig& cfg)
    : model_(require_model(std::move(model))),
      cfg_(require_valid(cfg)),
      mm_(*model_),
      n_(mm_.state_dim()),
      lower_(n_),
      upper_(n_),
      arrival_(mm_, cfg_),
      condensed_(mm_),
      full_(mm_, cfg_, cfg_.window),
      solver_(n_, cfg_),
      xhat_(Eigen::VectorXd::Zero(n_)),
      Xhat_(Eigen::VectorXd::Zero(n_ * (cfg_.window + 1))),
      H_(n_, n_),
      P_ref_(n_, n_),
      Q_(n_, n_),
      scratch_(n_, n_),
      H_ldlt_(n_),
      xpred_(n_),
      scale_(n_),
      nis_ws_{Eigen::VectorXd(n_), Eigen::MatrixXd(n_, n_), Eigen::MatrixXd(kChannels, n_),
              Eigen::MatrixXd(n_, kChannels), Eigen::MatrixXd(kChannels, kChannels),
              Eigen::LDLT<Eigen::MatrixXd>(kChannels), Eigen::VectorXd(kChannels), Vector6{}, Vector6{}},
      conformance_(cfg_),
      I_n_(Eigen::MatrixXd::Identity(n_, n_)),
      sensed_(cfg_.sensed) {
  const int m = model_->modes();
  // G12: Table II's v_min, lowered to 10 % below the slowest trained stride when the model has
  // seen slower walking than that bound allows (never below 0.1 Hz).
  const double v_floor = std::max(0.1, std::min(cfg_.v_min, 0.9 / model_->stats().stride_time_max_s));
  lower_ << v_floor, -HUGE_VAL, cfg_.ds_min, Eigen::VectorXd::Constant(m, -cfg_.latent_bound);
  upper_ << cfg_.v_max, HUGE_VAL, cfg_.ds_max, Eigen::VectorXd::Constant(m, cfg_.latent_bound);
  solver_.set_bounds(lower_, upper_);
  window_.reserve(static_cast<std::size_t>(cfg_.window) + 1);
  init_buffer_.reserve(static_cast<std::size_t>(cfg_.init_window_s * 1000.0) + 64);  // up to 1 kHz
  full_solvers_.resize(static_cast<std::size_t>(cfg_.window) + 1);
  wd_.prior_mean = Eigen::VectorXd::Zero(n_);
  wd_.prior_info = Eigen::MatrixXd::Identity(n_, n_);
  if (cfg_.formulation == MheFormulation::Full) {
    H_full_.resize(n_ * (cfg_.window + 1), n_ * (cfg_.window + 1));
  }
  // Mean-gait projection (x* = 0) for the start-up grid, and its velocity RMS at the mean
  // stride time, the yardstick of "is this walking".
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(std::max(m, 1));
  mm_.project(zero.data(), mean_projection_);
  const double v_typ = 1.0 / model_->stats().stride_time_mean_s;
  double ss = 0.0;
  const int kPoints = 100;
  for (int i = 0; i < kPoints; ++i)
    for (Joint j : kAllJoints) {
      const double q = v_typ * model_->joint_value(j, static_cast<double>(i) / kPoints, 0, zero.head(m));
      ss += q * q;
    }
  model_velocity_rms_ = std::sqrt(ss / (kPoints * kJointsPerLeg));
  // G42: a personal model knows where this person's events fall in its phase.
  sensed_.set_prior(model_->subject_timing().offset, model_->subject_timing().events);
  reset();
}

GaitEstimator::~GaitEstimator() = default;

void GaitEstimator::reset() {
  window_.clear();
  init_buffer_.clear();
  have_solution_ = false;
  have_scaling_ = false;
  have_last_ = false;
  solver_failures_ = 0;
  conformance_.forget_subject();  // a new subject (or none): its level is unknown (G5)
  pending_reinit_ = pending_diverged_ = false;
  sensed_.reset();  // a new subject: its event timings are unknown again (G9)
  est_ = GaitEstimate{};
  est_.x = Eigen::VectorXd::Zero(n_);
  // The model's mean stride, inside the bounds: a configured v_max below it must hold from step 0.
  est_.x(kIdxV) = std::clamp(1.0 / model_->stats().stride_time_mean_s, lower_(kIdxV), upper_(kIdxV));
  est_.x(kIdxDs) = std::clamp(0.5, lower_(kIdxDs), upper_(kIdxDs));
  est_.P = Eigen::MatrixXd::Identity(n_, n_);
  publish_sensed();  // G16: the configured sensor kinds are known before any report
}

void GaitEstimator::start_from(double t_s, const Eigen::VectorXd& mean, const Eigen::MatrixXd& cov) {
  if (mean.size() != n_ || cov.rows() != n_ || cov.cols() != n_ || !mean.allFinite() || !cov.allFinite()) {
    throw std::invalid_argument("start_from: need a finite state of size " + std::to_string(n_));
  }
  reset();
  arrival_.reset(t_s, mean.cwiseMax(lower_).cwiseMin(upper_), cov);
  est_.x = arrival_.mean();
  est_.P = cov;
  est_.t_s = t_s;
  est_.mode = EstimatorMode::Tracking;
  last_t_ = t_s;
  have_last_ = true;
}

double GaitEstimator::measurement_variance(double v) const {
  const double vv = std::max(v, lower_(kIdxV));
  // eq. (30) is the model's own residual; a real sensor adds its noise on top (G1).
  return vv * vv * model_->sigma2() + cfg_.velocity_noise_std * cfg_.velocity_noise_std;
}

SampleVerdict GaitEstimator::check(const VelocitySample& s) const {
  if (!std::isfinite(s.t_s)) return SampleVerdict::NonFinite;
  if ((s.valid & kAllChannelsValid) == 0) return SampleVerdict::NoValidChannel;
  for (int ch = 0; ch < kChannels; ++ch)
    if ((s.valid & (1u << ch)) && !std::isfinite(s.z(ch))) return SampleVerdict::NonFinite;
  if (have_last_ && !(s.t_s > last_t_)) return SampleVerdict::TimeNotIncreasing;
  return SampleVerdict::Accepted;
}

SampleVerdict GaitEstimator::step(const VelocitySample& sample) {
  const SampleVerdict verdict = check(sample);
  if (verdict != SampleVerdict::Accepted) {
    ++rejected_[static_cast<int>(verdict)];
    return verdict;
  }
  const double gap = have_last_ ? sample.t_s - last_t_ : 0.0;
  est_.after_gap = gap > 1.5 * cfg_.sample_time_s;
  est_.reinitialized = false;
  est_.diverged = false;
  if (gap > cfg_.gap_reset_s) {
    // Too long without data to trust the phase: start over, from fresh samples only.
    if (est_.mode == EstimatorMode::Tracking) start_initialization(false);
    init_buffer_.clear();
  }
  last_t_ = sample.t_s;
  have_last_ = true;
  ++est_.steps;

  // The start-up buffer always holds the most recent init_window_s (at least), so a
  // re-initialization can lock on again at once. The oldest sample goes only while the rest
  // still spans init_window_s, whatever the sample rate.
  if (init_buffer_.size() == init_buffer_.capacity()) init_buffer_.erase(init_buffer_.begin());
  init_buffer_.push_back(sample);
  while (init_buffer_.size() > 2 && sample.t_s - init_buffer_[1].t_s >= cfg_.init_window_s) {
    init_buffer_.erase(init_buffer_.begin());
  }

  if (est_.mode == EstimatorMode::Tracking) {
    track(sample);
    if (pending_reinit_) {
      start_initialization(pending_diverged_);
      initialize_from_buffer();
    }
  } else {
    if (est_.mode == EstimatorMode::WaitingForData) est_.mode = EstimatorMode::Initializing;
    est_.t_s = sample.t_s;
    const double span = init_buffer_.back().t_s - init_buffer_.front().t_s;
    if (span >= cfg_.init_window_s) initialize_from_buffer();
  }
  return SampleVerdict::Accepted;
}

void GaitEstimator::start_initialization(bool diverged) {
  est_.mode = EstimatorMode::Initializing;
  est_.reinitialized = true;
  est_.diverged = diverged;
  ++est_.reinitializations;
  sensed_.restart();  // the same subject: keep its event timings (G9), forget the order history
  publish_sensed();
  window_.clear();
  have_solution_ = false;
  have_scaling_ = false;
  solver_failures_ = 0;
  conformance_.restart();  // the same subject: its own level f is kept (G5)
  pending_reinit_ = pending_diverged_ = false;
  arrival_.set_process_noise_scale(1.0);
}

void GaitEstimator::track(const VelocitySample& s) {
  update_conformance(s);
  if (static_cast<int>(window_.size()) == cfg_.window) {
    absorb_leaving_sample();
    const double t_old = window_.front().t_s;
    window_.erase(window_.begin());
    if (cfg_.formulation == MheFormulation::Condensed && !window_.empty()) {
      propagate_state(xhat_, window_.front().t_s - t_old);  // warm start: shift one sample
    }
  }
  window_.push_back(s);
  solve_window();
  publish_current(s.t_s);
  note_forecasts();
}

void GaitEstimator::absorb_leaving_sample() {
  const VelocitySample& s0 = window_.front();
  // R as the last solve weighted this sample (eq. 30 at that solve's warm-start v), so the
  // prior carries exactly the information the window had.
  const double meas_var = 1.0 / wd_.meas_weight;
  if (cfg_.formulation == MheFormulation::Condensed) {
    arrival_.absorb(s0, xhat_, meas_var, lower_, upper_);
  } else {
    const auto x1 = Xhat_.segment(n_, n_);
    arrival_.absorb(s0, x1, meas_var, lower_, upper_);
    // Shift the full trajectory: x_1..x_K become x_0..x_{K-1}.
    const int K = static_cast<int>(window_.size());
    for (int i = 0; i < K; ++i) Xhat_.segment(i * n_, n_) = Xhat_.segment((i + 1) * n_, n_);
  }
}

void GaitEstimator::solve_window() {
  const int count = static_cast<int>(window_.size());
  wd_.samples = window_.data();
  wd_.count = count;
  SolveResult r;
  if (cfg_.formulation == MheFormulation::Condensed) {
    wd_.t_ref = window_.front().t_s;
    arrival_.prior_at(wd_.t_ref, wd_.prior_mean, P_ref_);
    H_ldlt_.compute(P_ref_);
    wd_.prior_info = H_ldlt_.solve(I_n_);
    if (!have_solution_) xhat_ = wd_.prior_mean;
    wd_.meas_weight = 1.0 / measurement_variance(xhat_(kIdxV));
    condensed_.set_data(&wd_);
    // Scale by the curvature: the previous step's Gauss–Newton Hessian is close enough; after
    // a (re)start compute it at the warm start.
    if (!have_scaling_) condensed_.gauss_newton(xhat_, H_);
    // Into a member (a Ref to the expression would allocate); the cost's Hessian is 2 H.
    scale_ = (2.0 * H_.diagonal()).cwiseSqrt();
    solver_.set_scaling(scale_);
    r = solver_.solve(condensed_, xhat_);
  } else {
    wd_.t_ref = arrival_.time();
    wd_.prior_mean = arrival_.mean();
    H_ldlt_.compute(arrival_.cov());
    wd_.prior_info = H_ldlt_.solve(I_n_);
    const int dim = n_ * (count + 1);
    if (!have_solution_) {
      Xhat_.head(n_) = arrival_.mean();
      for (int i = 0; i < count; ++i) {
        Xhat_.segment((i + 1) * n_, n_) = Xhat_.segment(i * n_, n_);
        propagate_state(Xhat_.segment((i + 1) * n_, n_), window_[static_cast<std::size_t>(i)].t_s -
                                                              (i == 0 ? wd_.t_ref : window_[static_cast<std::size_t>(i) - 1].t_s));
      }
    } else {
      // Newest state: the previous newest propagated to the new sample.
      const double tau = window_.back().t_s - (count >= 2 ? window_[static_cast<std::size_t>(count) - 2].t_s : wd_.t_ref);
      Xhat_.segment(count * n_, n_) = Xhat_.segment((count - 1) * n_, n_);
      propagate_state(Xhat_.segment(count * n_, n_), tau);
    }
    auto& solver = full_solvers_[static_cast<std::size_t>(count)];
    if (!solver) {  // one NLopt object per window fill; all exist after the first window
      solver = std::make_unique<SlsqpSolver>(dim, cfg_);
      solver->set_bounds(lower_.replicate(count + 1, 1), upper_.replicate(count + 1, 1));
      solver->set_max_evaluations(cfg_.max_evaluations_full);
      // Consecutive states are tied by Q^-1 (~1e7-1e8): diagonal scaling leaves that coupling,
      // SLSQP's first steps are tiny, and xtol (or a loose ftol) would stop it there (measured:
      // cost 300 instead of 4). Stop on a tight ftol and the cap only.
      solver->set_xtol_rel(0.0);
      solver->set_ftol_rel(cfg_.ftol_rel_full);
    }
    wd_.meas_weight = 1.0 / measurement_variance(Xhat_(count * n_ + kIdxV));
    full_.set_data(&wd_);
    auto Hs = H_full_.topLeftCorner(dim, dim);
    full_.gauss_newton(Xhat_.head(dim), Hs);
    solver->set_scaling((2.0 * Hs.diagonal()).cwiseSqrt());  // the cost's Hessian is 2 H
    r = solver->solve(full_, Xhat_.head(dim));
  }
  have_solution_ = true;
  est_.status = r.status;
  est_.evaluations = r.evaluations;
  est_.cost = r.cost;
  solver_failures_ = solver_ok(r.status) ? 0 : solver_failures_ + 1;
  if (solver_failures_ >= kMaxSolverFailures) pending_reinit_ = true;
}

void GaitEstimator::publish_current(double t) {
  if (cfg_.formulation == MheFormulation::Condensed) {
    condensed_.gauss_newton(xhat_, H_);
    H_ldlt_.compute(H_);
    P_ref_ = H_ldlt_.solve(I_n_);
    const double tau = t - window_.front().t_s;
    est_.x = xhat_;
    propagate_state(est_.x, tau);
    est_.P = P_ref_;
    propagate_covariance(cfg_, tau, est_.P, scratch_);  // the window's own process noise
    have_scaling_ = true;
  } else {
    const int count = static_cast<int>(window_.size());
    const int dim = n_ * (count + 1);
    auto Hs = H_full_.topLeftCorner(dim, dim);
    full_.gauss_newton(Xhat_.head(dim), Hs);
    // Covariance of the newest state: the last block of H^-1 (solve against the last n unit
    // vectors only).
    Eigen::MatrixXd E = Eigen::MatrixXd::Zero(dim, n_);
    E.bottomRows(n_).setIdentity();
    const Eigen::MatrixXd cols = Hs.ldlt().solve(E);
    est_.P = cols.bottomRows(n_);
    est_.x = Xhat_.segment(count * n_, n_);
  }
  scratch_ = est_.P.transpose();
  est_.P = 0.5 * (est_.P + scratch_);
  est_.t_s = t;
  est_.mode = EstimatorMode::Tracking;
}

double GaitEstimator::window_cost(const Eigen::VectorXd& x, Eigen::VectorXd* grad) {
  if (window_.empty()) throw std::logic_error("window_cost: empty window");
  if (grad) grad->resize(n_);
  return condensed_.cost(x.data(), grad ? grad->data() : nullptr);
}

}  // namespace gaitcast

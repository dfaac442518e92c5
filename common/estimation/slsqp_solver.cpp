#include "estimation/slsqp_solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <new>
#include <nlopt.hpp>
#include <stdexcept>

namespace gaitcast {

SlsqpSolver::SlsqpSolver(int dim, const EstimatorConfig& cfg)
    : dim_(dim),
      opt_(std::make_unique<nlopt::opt>(nlopt::LD_SLSQP, static_cast<unsigned>(dim))),
      x_(static_cast<std::size_t>(dim)),
      lower_(static_cast<std::size_t>(dim), -HUGE_VAL),
      upper_(static_cast<std::size_t>(dim), HUGE_VAL),
      best_x_(static_cast<std::size_t>(dim)),
      scale_(static_cast<std::size_t>(dim), 1.0),
      scaled_lower_(static_cast<std::size_t>(dim)),
      scaled_upper_(static_cast<std::size_t>(dim)),
      x_unscaled_(static_cast<std::size_t>(dim)),
      grad_unscaled_(static_cast<std::size_t>(dim)),
      cache_y_(static_cast<std::size_t>(dim)) {
  // The C-style callback avoids nlopt's std::vector copies of x and grad on every evaluation.
  opt_->set_min_objective(&SlsqpSolver::objective, this);
  opt_->set_ftol_rel(cfg.ftol_rel);
  opt_->set_xtol_rel(cfg.xtol_rel);
  opt_->set_maxeval(cfg.max_evaluations);
}

SlsqpSolver::~SlsqpSolver() = default;

void SlsqpSolver::set_bounds(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  std::copy(lower.data(), lower.data() + dim_, lower_.begin());
  std::copy(upper.data(), upper.data() + dim_, upper_.begin());
  apply_bounds();
}

void SlsqpSolver::set_scaling(const Eigen::Ref<const Eigen::VectorXd>& d) {
  for (int i = 0; i < dim_; ++i) {
    const double di = d(i);
    scale_[static_cast<std::size_t>(i)] = (std::isfinite(di) && di > 0.0) ? di : 1.0;
  }
  apply_bounds();
}

void SlsqpSolver::apply_bounds() {
  for (std::size_t i = 0; i < scale_.size(); ++i) {
    // Infinite bounds stay infinite under scaling.
    scaled_lower_[i] = lower_[i] * scale_[i];
    scaled_upper_[i] = upper_[i] * scale_[i];
  }
  opt_->set_lower_bounds(scaled_lower_);
  opt_->set_upper_bounds(scaled_upper_);
}

void SlsqpSolver::set_max_evaluations(int n) { opt_->set_maxeval(n); }
void SlsqpSolver::set_xtol_rel(double tol) { opt_->set_xtol_rel(tol); }
void SlsqpSolver::set_ftol_rel(double tol) { opt_->set_ftol_rel(tol); }

double SlsqpSolver::objective(unsigned n, const double* y, double* grad, void* data) {
  auto* self = static_cast<SlsqpSolver*>(data);
  // SLSQP asks for f alone in its line search and then again for f and the gradient at the
  // accepted point. The gradient costs little beyond f here, so always compute both and answer
  // a repeated point from the cache (halves the model evaluations per step).
  double f;
  if (self->cache_valid_ && std::equal(y, y + n, self->cache_y_.begin())) {
    f = self->cache_f_;
  } else {
    for (unsigned i = 0; i < n; ++i) self->x_unscaled_[i] = y[i] / self->scale_[i];
    f = self->problem_->cost(self->x_unscaled_.data(), self->grad_unscaled_.data());
    std::copy(y, y + n, self->cache_y_.begin());
    self->cache_f_ = f;
    self->cache_valid_ = true;
    ++self->evals_;
    if (std::isfinite(f) && f < self->best_f_) {
      self->best_f_ = f;
      std::copy(self->x_unscaled_.begin(), self->x_unscaled_.end(), self->best_x_.begin());
    }
  }
  if (grad) {
    for (unsigned i = 0; i < n; ++i) grad[i] = self->grad_unscaled_[i] / self->scale_[i];  // dJ/dy = dJ/dx / d
  }
  // A non-finite cost would poison SLSQP's quasi-Newton update; report it as huge instead.
  return std::isfinite(f) ? f : std::numeric_limits<double>::max();
}

SolveResult SlsqpSolver::solve(WindowProblem& problem, Eigen::Ref<Eigen::VectorXd> x) {
  problem_ = &problem;
  for (int i = 0; i < dim_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    best_x_[k] = std::clamp(x(i), lower_[k], upper_[k]);
    // Clip again in scaled coordinates: the product can round a hair outside the bound.
    x_[k] = std::clamp(best_x_[k] * scale_[k], scaled_lower_[k], scaled_upper_[k]);
  }
  best_f_ = std::numeric_limits<double>::infinity();
  cache_valid_ = false;  // the problem's data changed since the last solve
  evals_ = 0;
  SolveResult r;
  double f = 0.0;
  try {
    switch (opt_->optimize(x_, f)) {
      case nlopt::SUCCESS: r.status = SolverStatus::Success; break;
      case nlopt::FTOL_REACHED: r.status = SolverStatus::FtolReached; break;
      case nlopt::XTOL_REACHED: r.status = SolverStatus::XtolReached; break;
      case nlopt::MAXEVAL_REACHED: r.status = SolverStatus::MaxEvalReached; break;
      case nlopt::MAXTIME_REACHED: r.status = SolverStatus::MaxTimeReached; break;
      case nlopt::STOPVAL_REACHED: r.status = SolverStatus::StopvalReached; break;
      default: r.status = SolverStatus::Failure; break;
    }
  } catch (const nlopt::roundoff_limited&) {
    r.status = SolverStatus::RoundoffLimited;
  } catch (const nlopt::forced_stop&) {
    r.status = SolverStatus::ForcedStop;
  } catch (const std::invalid_argument&) {
    r.status = SolverStatus::InvalidArgs;
  } catch (const std::bad_alloc&) {
    r.status = SolverStatus::OutOfMemory;
  } catch (const std::runtime_error&) {
    r.status = SolverStatus::Failure;
  }
  r.evaluations = evals_;
  // Keep the best point seen: on success it is the returned point or better.
  if (std::isfinite(best_f_)) {
    // Clamp: unscaling y / d can round a hair outside a bound, and callers rely on eq. (22)-(24).
    for (int i = 0; i < dim_; ++i) {
      const auto k = static_cast<std::size_t>(i);
      x(i) = std::clamp(best_x_[k], lower_[k], upper_[k]);
    }
    r.cost = best_f_;
  } else {
    for (int i = 0; i < dim_; ++i) x(i) = best_x_[static_cast<std::size_t>(i)];  // the clipped start
    r.cost = std::numeric_limits<double>::quiet_NaN();
    if (solver_ok(r.status)) r.status = SolverStatus::Failure;
  }
  problem_ = nullptr;
  return r;
}

}  // namespace gaitcast

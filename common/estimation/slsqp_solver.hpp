#pragma once
/// @file slsqp_solver.hpp
/// @brief One reusable NLopt LD_SLSQP instance with bounds, mapping every outcome to
/// SolverStatus and keeping the best point evaluated (SLSQP's returned point can be worse
/// than one it tried, and NLopt 2.7's C++ API throws on roundoff_limited/forced_stop/failure);
/// variables scaled by the cost's curvature, evaluations capped (docs/method.md G3).

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "estimation/estimator_config.hpp"
#include "estimation/window_problem.hpp"

namespace nlopt {
class opt;
}

namespace gaitcast {

struct SolveResult {
  SolverStatus status = SolverStatus::NotRun;
  double cost = 0.0;
  int evaluations = 0;  ///< distinct points evaluated (repeats answered from a cache)
};

class SlsqpSolver {
 public:
  /// Creates the NLopt object for `dim` variables (allocates; do this at start-up).
  SlsqpSolver(int dim, const EstimatorConfig& cfg);
  ~SlsqpSolver();
  SlsqpSolver(const SlsqpSolver&) = delete;
  SlsqpSolver& operator=(const SlsqpSolver&) = delete;

  int dim() const { return dim_; }
  void set_bounds(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper);
  void set_max_evaluations(int n);
  void set_xtol_rel(double tol);
  void set_ftol_rel(double tol);
  /// Diagonal variable scaling y = d .* x used inside the solve (d > 0). SLSQP restarts its
  /// quasi-Newton Hessian from the identity on every call; scaling each variable by the square
  /// root of its curvature (the diagonal of the cost's Hessian, 2 x the Gauss–Newton
  /// information) makes that start nearly right: ~7 evaluations per warm-started step instead
  /// of 40+ (G3; why not full whitening: docs/estimator.md).
  /// Ones by default.
  void set_scaling(const Eigen::Ref<const Eigen::VectorXd>& d);

  /// Minimizes problem.cost from x (clipped into the bounds first; NLopt rejects a start a
  /// hair outside them). On return x holds the best finite point evaluated.
  SolveResult solve(WindowProblem& problem, Eigen::Ref<Eigen::VectorXd> x);

 private:
  static double objective(unsigned n, const double* x, double* grad, void* data);

  int dim_;
  std::unique_ptr<nlopt::opt> opt_;
  void apply_bounds();

  std::vector<double> x_, lower_, upper_, best_x_;
  std::vector<double> scale_, scaled_lower_, scaled_upper_, x_unscaled_, grad_unscaled_;
  std::vector<double> cache_y_;  // last point evaluated (scaled) with its f, grad_unscaled_
  double cache_f_ = 0.0;
  bool cache_valid_ = false;
  double best_f_ = 0.0;
  int evals_ = 0;
  WindowProblem* problem_ = nullptr;
};

}  // namespace gaitcast

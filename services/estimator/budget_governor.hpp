#pragma once
/// @file budget_governor.hpp
/// G31a (docs/method.md): the step budget (G31, StepBudget) set automatically from the host's
/// idle CPU. Past its capacity the pipeline collapses downstream of the MHE (the GaitState
/// delivery, the prediction service), not in it, so the estimator's own lateness and shedding
/// cannot tell when to decimate; a saturated host can: decimate before it is.

#include <algorithm>

namespace gaitcast::estimator {

struct BudgetGovernorConfig {
  double min_subject_hz = 0.0;  ///< the floor: never below this per subject; 0 = governor off
  double idle_target = 0.10;    ///< keep at least this share of the host's CPU idle
  double decrease = 0.85;       ///< on a saturated host: budget = decrease x the steps done
  double increase = 1.25;       ///< with twice the target idle: budget x increase
};

class BudgetGovernor {
 public:
  explicit BudgetGovernor(BudgetGovernorConfig cfg) : cfg_(cfg) {}
  bool enabled() const { return cfg_.min_subject_hz > 0.0; }
  /// Steps/s the workers may start, all subjects; 0 = no budget.
  double budget() const { return budget_; }

  /// One decision per period: `idle` the host's idle share over it, `steps_per_s` the MHE steps
  /// started, `shed_per_s` the samples shed (superseded, G31), `subjects` served. Multiplicative
  /// decrease below the target idle, multiplicative increase at twice it (a dead band between),
  /// lifted once it covers everything offered (so a load drop restores full rate at once).
  double update(double idle, double steps_per_s, double shed_per_s, int subjects) {
    if (!enabled()) return budget_ = 0.0;
    const double floor = cfg_.min_subject_hz * std::max(0, subjects);
    const double offered = steps_per_s + shed_per_s;
    if (idle < cfg_.idle_target) {
      if (steps_per_s > floor) budget_ = std::max(floor, cfg_.decrease * steps_per_s);
    } else if (budget_ > 0.0 && idle >= 2.0 * cfg_.idle_target) {
      budget_ *= cfg_.increase;
    }
    if (budget_ > 0.0 && budget_ >= offered && idle >= cfg_.idle_target) budget_ = 0.0;
    return budget_;
  }

 private:
  BudgetGovernorConfig cfg_;
  double budget_ = 0.0;
};

}  // namespace gaitcast::estimator

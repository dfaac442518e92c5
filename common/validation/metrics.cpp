#include "validation/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gaitcast::validation {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

const char* to_string(Signal s) {
  switch (s) {
    case Signal::Angle: return "angle";
    case Signal::Velocity: return "velocity";
    case Signal::Acceleration: return "acceleration";
    case Signal::Jerk: return "jerk";
  }
  return "unknown";
}

const char* horizon_key(int h) {
  static const char* const keys[kHorizons] = {"0.1", "0.5", "1.0"};
  return keys[h];
}

const char* rule_key(int rule) { return rule == 0 ? "next-cycle" : "grace"; }

void TrajectoryErrors::merge(const TrajectoryErrors& o) {
  for (std::size_t j = 0; j < cell.size(); ++j)
    for (std::size_t s = 0; s < cell[j].size(); ++s)
      for (std::size_t h = 0; h < cell[j][s].size(); ++h) cell[j][s][h].merge(o.cell[j][s][h]);
}

EventSummary summarize_event_errors(std::vector<double> e) {
  EventSummary s;
  std::sort(e.begin(), e.end());
  s.n = static_cast<std::int64_t>(e.size());
  s.median_ms = quantile_sorted(e, 0.5);
  s.q25_ms = quantile_sorted(e, 0.25);
  s.q75_ms = quantile_sorted(e, 0.75);
  s.p05_ms = quantile_sorted(e, 0.05);
  s.p95_ms = quantile_sorted(e, 0.95);
  s.outliers_over_1s = std::count_if(e.begin(), e.end(), [](double x) { return std::abs(x) > kEventOutlierMs; });
  return s;
}

double MetricBlock::phase_rmse_pct() const {
  return phase_n > 0 ? 100.0 * std::sqrt(phase_sq_sum / static_cast<double>(phase_n)) : kNaN;
}

std::vector<double> MetricBlock::event_errors_ms(int rule, GaitEvent ev) const {
  std::vector<double> out;
  for (const EventError& e : events[static_cast<std::size_t>(rule)])
    if (e.event == ev) out.push_back(e.error_ms());
  return out;
}

void MetricBlock::merge(const MetricBlock& o) {
  instants += o.instants;
  trajectory.merge(o.trajectory);
  for (std::size_t r = 0; r < events.size(); ++r) {
    events[r].insert(events[r].end(), o.events[r].begin(), o.events[r].end());
    event_coverage[r].merge(o.event_coverage[r]);
  }
  angle_coverage.merge(o.angle_coverage);
  velocity_coverage.merge(o.velocity_coverage);
  phase_sq_sum += o.phase_sq_sum;
  phase_n += o.phase_n;
}

void ModelRun::merge(const ModelRun& o) {
  main.merge(o.main);
  warmup.merge(o.warmup);
  for (const auto& [reason, n] : o.excluded) excluded[reason] += n;
  step_us.insert(step_us.end(), o.step_us.begin(), o.step_us.end());
  step_us_tracking.insert(step_us_tracking.end(), o.step_us_tracking.begin(), o.step_us_tracking.end());
  reinitializations += o.reinitializations;
  trials_never_locked += o.trials_never_locked;
  for (const auto& [key, n] : o.sensed_events) sensed_events[key] += n;
}

StepTimeSummary summarize_step_times(const std::vector<float>& step_us) {
  StepTimeSummary s;
  std::vector<double> v(step_us.begin(), step_us.end());
  std::sort(v.begin(), v.end());
  s.n = static_cast<std::int64_t>(v.size());
  s.p50_us = quantile_sorted(v, 0.5);
  s.p99_us = quantile_sorted(v, 0.99);
  s.max_us = v.empty() ? kNaN : v.back();
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean_us = v.empty() ? kNaN : sum / static_cast<double>(v.size());
  return s;
}

}  // namespace gaitcast::validation

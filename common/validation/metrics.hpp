#pragma once
/// @file metrics.hpp
/// @brief What the validation measures (paper §V), as accumulators that one trial fills and
/// that merge across trials, folds and threads.
///
/// - Table III: trajectory prediction error (predicted - measured) in % of the signal's range
///   in the trial, per joint (legs pooled), signal (angle, velocity, acceleration, jerk) and
///   horizon (10, 50, 100 % of the estimated stride time).
/// - Fig. 6: event timing error at 0.2 s before each true event, in ms (positive = predicted
///   late), per event and decision rule; summarized by median, quartiles, 5/95 % and the count
///   beyond 1 s.
/// - Beyond the paper: phase RMSE against the phase interpolated between true ICs, and 95 %
///   interval coverage of angles, velocities and event times.

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "vocabulary/gait_types.hpp"
#include "validation/statistics.hpp"

namespace gaitcast::validation {

constexpr int kSignals = 4;
enum class Signal : int { Angle = 0, Velocity = 1, Acceleration = 2, Jerk = 3 };
constexpr Signal kAllSignals[] = {Signal::Angle, Signal::Velocity, Signal::Acceleration, Signal::Jerk};
const char* to_string(Signal s);  ///< "angle", "velocity", "acceleration", "jerk"

/// Points A, B, C of Fig. 4 / Table III: fractions of the (estimated) current stride time.
constexpr int kHorizons = 3;
constexpr std::array<double, kHorizons> kHorizonFractions{0.1, 0.5, 1.0};
const char* horizon_key(int h);  ///< "0.1", "0.5", "1.0" (the metrics.json keys)

/// Decision rules of the predictor, indexed by static_cast<int>(EventRule).
constexpr int kRules = 2;
const char* rule_key(int rule);  ///< "next-cycle", "grace"

constexpr double kEventLeadS = 0.2;         ///< Fig. 6: predictions taken 0.2 s before the event
constexpr double kEventOutlierMs = 1000.0;  ///< Fig. 6 caption: outliers beyond 1 s

/// Table III cells: [joint][signal][horizon], errors in % of the signal range.
struct TrajectoryErrors {
  std::array<std::array<std::array<Moments, kHorizons>, kSignals>, kJointsPerLeg> cell{};
  Moments& at(Joint j, Signal s, int h) {
    return cell[static_cast<std::size_t>(j)][static_cast<std::size_t>(s)][static_cast<std::size_t>(h)];
  }
  const Moments& at(Joint j, Signal s, int h) const {
    return cell[static_cast<std::size_t>(j)][static_cast<std::size_t>(s)][static_cast<std::size_t>(h)];
  }
  void merge(const TrajectoryErrors& o);
};

/// One true event and what was predicted for it 0.2 s before (kept for the CSV and box plots).
struct EventError {
  std::int32_t trial = -1;  ///< index into the validation's trial list
  Leg leg = Leg::Left;
  GaitEvent event = GaitEvent::IC;
  double t_event_s = 0.0;   ///< true event time
  double t_query_s = 0.0;   ///< time of the estimate used (last one at or before t_event - 0.2 s)
  double predicted_s = 0.0; ///< predicted absolute event time (t_query + predicted time-to-event)
  double std_s = 0.0;       ///< predicted standard deviation of the event time
  double error_ms() const { return (predicted_s - t_event_s) * 1000.0; }
};

/// Box-plot numbers of Fig. 6 (type-7 quantiles); NaN fields when n = 0.
struct EventSummary {
  std::int64_t n = 0;
  double median_ms = 0, q25_ms = 0, q75_ms = 0, p05_ms = 0, p95_ms = 0;
  std::int64_t outliers_over_1s = 0;  ///< |error| > 1 s; counted, still inside the quantiles
  double iqr_ms() const { return q75_ms - q25_ms; }
};
EventSummary summarize_event_errors(std::vector<double> errors_ms);

/// Everything measured over one set of instants (the main figures, or the warm-up stride).
struct MetricBlock {
  std::int64_t instants = 0;  ///< locked estimates evaluated
  TrajectoryErrors trajectory;
  std::array<std::vector<EventError>, kRules> events;  ///< by rule
  Coverage angle_coverage, velocity_coverage;          ///< pooled over joints, legs, horizons
  std::array<Coverage, kRules> event_coverage;
  double phase_sq_sum = 0.0;  ///< sum of squared phase errors, cycles^2
  std::int64_t phase_n = 0;
  /// RMS phase error in % of a cycle; NaN when no instant had a true phase.
  double phase_rmse_pct() const;
  /// Error values (ms) of one rule and event type, in recording order.
  std::vector<double> event_errors_ms(int rule, GaitEvent ev) const;
  void merge(const MetricBlock& o);
};

/// One model (latent or mean-only baseline) run over a set of trials.
struct ModelRun {
  MetricBlock main;    ///< after the warm-up stride: the paper's figures
  MetricBlock warmup;  ///< the first stride of each trial (estimator locking on)
  /// What was left out and why: reason -> count (instants, predictions, events, samples).
  std::map<std::string, std::int64_t> excluded;
  std::vector<float> step_us;  ///< wall time of every GaitEstimator::step(), microseconds
  /// The subset of steps that were tracking before and after (no start-up grid search/replay).
  std::vector<float> step_us_tracking;
  std::int64_t reinitializations = 0;
  std::int64_t trials_never_locked = 0;
  /// Simulated foot sensor: reports made ("reported", "reported_false") and the estimator's
  /// verdict on each (to_string(EventVerdict) -> count).
  std::map<std::string, std::int64_t> sensed_events;
  void merge(const ModelRun& o);
};

/// Percentiles of step times: p50, p99, max (NaN when empty).
struct StepTimeSummary {
  double p50_us = 0, p99_us = 0, max_us = 0, mean_us = 0;
  std::int64_t n = 0;
};
StepTimeSummary summarize_step_times(const std::vector<float>& step_us);

}  // namespace gaitcast::validation

// Validation metrics on constructed cases with known answers (issue 4): a perfect predictor
// scores zero error and full coverage, a constant lag shows up as exactly that event bias, and
// the building blocks (moments, quantiles, warm-up, true phase) match hand computations.
#include <gtest/gtest.h>

#include <cmath>

#include "validation/scoring.hpp"
#include "validation/trial_runner.hpp"

namespace gaitcast::validation {
namespace {


/// 5 s at 100 Hz, a different sine per channel; left IC every 1.0 s from 0.2 s, right from 0.7 s,
/// TO 0.6 s after each IC.
Trial sine_trial() {
  Trial t;
  t.subject_id = "sine";
  t.trial_name = "sine_01";
  t.rate_hz = 100.0;
  const int n = 501;
  t.time_s.resize(n);
  t.angles_rad.resize(n, kChannels);
  for (int i = 0; i < n; ++i) {
    t.time_s(i) = i / 100.0;
    for (int c = 0; c < kChannels; ++c) t.angles_rad(i, c) = (0.2 + 0.05 * c) * std::sin(2 * kPi * (t.time_s(i) + 0.1 * c));
  }
  for (double ic = 0.2; ic < 5.0; ic += 1.0) {
    t.events.push_back({ic, Leg::Left, GaitEvent::IC});
    t.events.push_back({ic + 0.5, Leg::Right, GaitEvent::IC});
    if (ic + 0.6 <= 5.0) t.events.push_back({ic + 0.6, Leg::Left, GaitEvent::TO});
  }
  std::sort(t.events.begin(), t.events.end(), [](const EventMark& a, const EventMark& b) { return a.time_s < b.time_s; });
  return t;
}

/// Predicts exactly what will be measured, plus `offset_frac` of each signal's range.
HorizonPredictFn oracle(const TrialTruth& truth, double t_s, double offset_frac, double sigma) {
  return [&truth, t_s, offset_frac, sigma](double h, HorizonPrediction& hp) {
    for (int c = 0; c < kChannels; ++c) {
      JointPrediction& jp = hp.channel[static_cast<std::size_t>(c)];
      SignalPrediction* sig[kSignals] = {&jp.angle, &jp.velocity, &jp.acceleration, &jp.jerk};
      for (Signal s : kAllSignals) {
        sig[static_cast<int>(s)]->value = truth.measured(s, c, t_s + h) + offset_frac * truth.range(s, c);
        sig[static_cast<int>(s)]->std = sigma;
      }
    }
  };
}

TEST(ValidationStatistics, MomentsAndQuantilesMatchHandValues) {
  Moments a, b, all;
  for (double x : {1.0, 2.0}) a.add(x), all.add(x);
  for (double x : {3.0, 4.0, 10.0}) b.add(x), all.add(x);
  a.merge(b);
  EXPECT_EQ(a.n(), 5);
  EXPECT_NEAR(a.mean(), 4.0, 1e-12);
  EXPECT_NEAR(a.std(), std::sqrt(50.0 / 4.0), 1e-12);  // sum of squared deviations 50, n - 1 = 4
  EXPECT_NEAR(a.std(), all.std(), 1e-12);
  EXPECT_TRUE(std::isnan(Moments{}.mean()));
  // numpy.percentile(range(1, 11), [5, 25, 50, 95]) = 1.45, 3.25, 5.5, 9.55 (type 7)
  const std::vector<double> v{1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  EXPECT_NEAR(quantile_sorted(v, 0.05), 1.45, 1e-12);
  EXPECT_NEAR(quantile_sorted(v, 0.25), 3.25, 1e-12);
  EXPECT_NEAR(quantile_sorted(v, 0.5), 5.5, 1e-12);
  EXPECT_NEAR(quantile_sorted(v, 0.95), 9.55, 1e-12);
  const EventSummary s = summarize_event_errors({-1500.0, 10.0, 20.0, 30.0, 1200.0});
  EXPECT_EQ(s.n, 5);
  EXPECT_EQ(s.outliers_over_1s, 2);  // counted, and still inside the quantiles:
  EXPECT_DOUBLE_EQ(s.median_ms, 20.0);
}

TEST(ValidationScoring, PerfectPredictorHasZeroErrorAndFullCoverage) {
  const Trial trial = sine_trial();
  const TrialTruth truth(trial, FilterConfig{});
  MetricBlock blk;
  Excluded excl;
  for (int i = 50; i <= 490; ++i) score_trajectory(truth, i / 100.0, 1.0, oracle(truth, i / 100.0, 0.0, 1e-3), blk, excl, "");
  for (Joint j : kAllJoints)
    for (Signal s : kAllSignals)
      for (int h = 0; h < kHorizons; ++h) {
        const Moments& m = blk.trajectory.at(j, s, h);
        ASSERT_GT(m.n(), 0);
        EXPECT_NEAR(m.mean(), 0.0, 1e-9);
        EXPECT_NEAR(m.std(), 0.0, 1e-9);
      }
  EXPECT_DOUBLE_EQ(blk.angle_coverage.fraction(), 1.0);
  EXPECT_DOUBLE_EQ(blk.velocity_coverage.fraction(), 1.0);
  // Horizons past the trial end are counted, not scored: 1.0 stride from t > 4.0 s.
  EXPECT_EQ(excl["predictions_past_trial_end_h1.0"], 90);
  EXPECT_EQ(blk.trajectory.at(Joint::Knee, Signal::Angle, 2).n(), 2 * 351);  // 2 legs pooled
}

TEST(ValidationScoring, ConstantOffsetIsThatPercentOfRange) {
  const Trial trial = sine_trial();
  const TrialTruth truth(trial, FilterConfig{});
  MetricBlock blk;
  Excluded excl;
  for (int i = 50; i <= 390; ++i) score_trajectory(truth, i / 100.0, 1.0, oracle(truth, i / 100.0, 0.03, 1e-6), blk, excl, "");
  EXPECT_NEAR(blk.trajectory.at(Joint::Hip, Signal::Jerk, 1).mean(), 3.0, 1e-9);
  EXPECT_NEAR(blk.trajectory.at(Joint::Ankle, Signal::Angle, 0).std(), 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(blk.angle_coverage.fraction(), 0.0);  // 3 % of range is far outside 1.96 x 1e-6
}

/// Snapshots every 10 ms predicting each event `lag_s` late with std `sigma`.
std::vector<EventSnapshot> lagged_snapshots(const Trial& trial, double lag_s, double sigma, double t0) {
  std::vector<EventSnapshot> snaps;
  for (int i = 0; t0 + i / 100.0 <= 5.0; ++i) {
    const double t = t0 + i / 100.0;
    EventSnapshot s;
    s.t_s = t;
    s.locked = true;
    for (int r = 0; r < kRules; ++r)
      for (int l = 0; l < kLegs; ++l)
        for (int k = 0; k < kEvents; ++k) {
          double next = NAN;  // the next true event of that leg and kind after t
          for (const EventMark& e : trial.events)
            if (static_cast<int>(e.leg) == l && static_cast<int>(e.event) == k && e.time_s > t) {
              next = e.time_s;
              break;
            }
          s.at_s[r][l][k] = next + lag_s;
          s.std_s[r][l][k] = sigma;
        }
    snaps.push_back(s);
  }
  return snaps;
}

TEST(ValidationScoring, ConstantLagGivesThatEventBias) {
  const Trial trial = sine_trial();
  const std::array<bool, kEvents> has{true, false, false, true};
  for (double lag : {0.0, 0.03, -0.05}) {
    ModelRun run;
    score_events(trial.events, 0, has, lagged_snapshots(trial, lag, 0.01, 0.0), 0.0, run);
    for (int r = 0; r < kRules; ++r)
      for (GaitEvent ev : {GaitEvent::IC, GaitEvent::TO}) {
        const EventSummary s = summarize_event_errors(run.main.event_errors_ms(r, ev));
        ASSERT_GT(s.n, 0);
        EXPECT_NEAR(s.median_ms, 1000 * lag, 1e-6);
        EXPECT_NEAR(s.iqr_ms(), 0.0, 1e-6);
        EXPECT_NEAR(s.p05_ms, s.p95_ms, 1e-6);
      }
    // |lag| = 0 is inside +-1.96 x 10 ms; 30 and 50 ms are not.
    EXPECT_DOUBLE_EQ(run.main.event_coverage[0].fraction(), lag == 0.0 ? 1.0 : 0.0);
  }
}

TEST(ValidationScoring, EventsUseTheLastEstimateAtOrBeforeLeadTime) {
  Trial trial = sine_trial();
  trial.events = {{0.15, Leg::Left, GaitEvent::IC}, {1.0, Leg::Left, GaitEvent::IC}, {2.0, Leg::Left, GaitEvent::FF},
                  {3.0, Leg::Left, GaitEvent::IC}, {4.0, Leg::Left, GaitEvent::IC}};
  std::vector<EventSnapshot> snaps;
  for (double t : {0.5, 0.8, 0.81, 2.7, 3.79, 3.8, 3.81}) {
    EventSnapshot s;
    s.t_s = t;
    s.locked = t != 2.7;
    for (auto& a : s.at_s) for (auto& b : a) for (auto& c : b) c = t;  // "predicted": the query time
    snaps.push_back(s);
  }
  ModelRun run;
  score_events(trial.events, 7, {true, false, true, true}, snaps, /*warmup_end_s=*/0.9, run);
  EXPECT_EQ(run.excluded["events_before_first_estimate"], 1);  // IC at 0.15 s
  EXPECT_EQ(run.excluded["events_not_in_model_FF"], 1);
  EXPECT_EQ(run.excluded["events_not_locked"], 1);             // IC at 3.0 s: snapshot 2.7 unlocked
  ASSERT_EQ(run.warmup.events[0].size(), 1u);                  // IC at 1.0 s from 0.8 (< 0.9)
  EXPECT_DOUBLE_EQ(run.warmup.events[0][0].t_query_s, 0.8);    // 0.81 is after 1.0 - 0.2
  ASSERT_EQ(run.main.events[1].size(), 1u);                    // IC at 4.0 s from exactly 3.8
  EXPECT_DOUBLE_EQ(run.main.events[1][0].t_query_s, 3.8);
  EXPECT_EQ(run.main.events[1][0].trial, 7);
  EXPECT_NEAR(run.main.events[1][0].error_ms(), -200.0, 1e-9);
}

TEST(ValidationTruth, WarmupPhaseAndTimeToIc) {
  const Trial trial = sine_trial();
  const TrialTruth truth(trial, FilterConfig{});
  EXPECT_EQ(truth.strides(), 4 + 4);
  EXPECT_NEAR(truth.warmup_end_s(9.0), 0.0 + 1.0, 1e-12);  // first stride: left 0.2 -> 1.2
  EXPECT_NEAR(truth.true_phase(Leg::Left, 0.45), 0.25, 1e-12);
  EXPECT_NEAR(truth.true_phase(Leg::Right, 1.95), 0.25, 1e-12);
  EXPECT_TRUE(std::isnan(truth.true_phase(Leg::Left, 0.1)));  // before the first IC
  EXPECT_NEAR(truth.true_time_to_next_ic(Leg::Left, 1.0), 0.2, 1e-12);
  MetricBlock blk;
  Excluded excl;
  score_phase(truth, 1.95, 3.75, 2.25 + 0.02, blk, excl, "");  // left exact, right 2 % of a cycle late
  EXPECT_NEAR(blk.phase_rmse_pct(), 100.0 * std::sqrt(0.02 * 0.02 / 2), 1e-9);
  EXPECT_EQ(excl.count("phase_outside_true_ic_span"), 0u);
  score_phase(truth, 0.45, 3.25, 2.75, blk, excl, "");  // right leg: no IC before 0.45 s
  EXPECT_EQ(excl["phase_outside_true_ic_span"], 1);
}

}  // namespace
}  // namespace gaitcast::validation

// The estimator and predictor on realistic synthetic gait (known truth): a model trained on
// synthetic subjects tracks a different synthetic subject (issue 3's accuracy targets).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>

#include "data/preprocess.hpp"
#include "data/synth.hpp"
#include "estimation/estimator.hpp"
#include "estimation/predictor.hpp"
#include "learning/training.hpp"
#include "model_walk.hpp"

namespace gaitcast {
namespace {

std::shared_ptr<const GaitModel> synthetic_model(int modes) {
  Dataset data;
  for (int i = 1; i <= 8; ++i) {
    SynthConfig c;
    c.duration_s = 60;
    c.seed = 40 + static_cast<std::uint64_t>(i);
    data.trials.push_back(synthesize_walk(random_subject("train" + std::to_string(i), 3), c).trial);
  }
  TrainingConfig tc;
  tc.modes = modes;
  return std::make_shared<const GaitModel>(train_model(data, tc));
}

/// A synthetic subject's walk: subject id and seed, duration (s), walk seed.
SynthTrial walk_of(const std::string& id, std::uint64_t subject_seed, double duration_s, std::uint64_t seed) {
  SynthConfig c;
  c.duration_s = duration_s;
  c.seed = seed;
  return synthesize_walk(random_subject(id, subject_seed), c);
}

VelocitySample sample_at(const SynthTrial& st, const Kinematics& kin, Eigen::Index i) {
  VelocitySample s;
  s.t_s = st.trial.time_s(i);
  s.z = kin.velocity.row(i).transpose();
  return s;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

struct Result {
  std::vector<double> phase_err, v_err;  // |error| after the first stride
  std::vector<double> event_err_ms;      // predicted - true at 0.2 s before each event
  double first_lock_s = -1;
  bool bounds_ok = true;
};

Result run_walk(const std::shared_ptr<const GaitModel>& model, const SynthTrial& st, const EstimatorConfig& cfg) {
  const Kinematics kin = compute_kinematics(st.trial);
  GaitEstimator est(model, cfg);
  Predictor pred(*model);
  Result r;
  std::vector<GaitEstimate> history;  // for the event check
  history.reserve(static_cast<std::size_t>(st.trial.samples()));
  const double stride = st.truth.stride_time_s(0);
  for (Eigen::Index i = 0; i < st.trial.samples(); ++i) {
    VelocitySample s = sample_at(st, kin, i);
    est.step(s);
    const GaitEstimate& e = est.estimate();
    history.push_back(e);
    if (!e.locked()) continue;
    if (r.first_lock_s < 0) r.first_lock_s = s.t_s;
    for (int k = 0; k < e.x.size(); ++k)
      if (e.x(k) < est.lower_bounds()(k) || e.x(k) > est.upper_bounds()(k)) r.bounds_ok = false;
    if (s.t_s < stride) continue;
    r.phase_err.push_back(std::abs(testing::phase_error(e.s_l(), st.truth.phase_l(i))));
    r.phase_err.push_back(std::abs(testing::phase_error(e.s_r(), st.truth.phase_r(i))));
    r.v_err.push_back(std::abs(e.v() * st.truth.stride_time_s(i) - 1.0));
  }
  EventPrediction ep;
  for (const EventMark& ev : st.trial.events) {
    const double t_pred = ev.time_s - 0.2;
    if (t_pred < 2 * stride) continue;
    const auto idx = static_cast<std::size_t>(std::llround((t_pred - st.trial.time_s(0)) * st.trial.rate_hz));
    const GaitEstimate& e = history[idx];
    if (!e.locked()) continue;
    pred.predict_events(e, ep);
    const EventTiming& et = ep.legs[static_cast<std::size_t>(ev.leg)][static_cast<std::size_t>(ev.event)];
    r.event_err_ms.push_back((et.at_s - ev.time_s) * 1000.0);
  }
  return r;
}

TEST(EstimatorSynthetic, TracksPhaseSpeedAndEvents) {
  auto model = synthetic_model(10);
  const SynthTrial st = walk_of("test", 11, 40, 777);
  const Result r = run_walk(model, st, EstimatorConfig{});
  ASSERT_GT(r.first_lock_s, 0);
  EXPECT_LT(r.first_lock_s, st.truth.stride_time_s(0)) << "locks on within the first stride";
  EXPECT_TRUE(r.bounds_ok);
  ASSERT_FALSE(r.phase_err.empty());
  EXPECT_LT(median(r.phase_err), 0.01) << "phase error under 1 % of a cycle";
  EXPECT_LT(median(r.v_err), 0.01) << "v within 1 %";
  ASSERT_GT(r.event_err_ms.size(), 100u);
  std::vector<double> abs_err;
  for (double e : r.event_err_ms) abs_err.push_back(std::abs(e));
  EXPECT_LT(median(abs_err), 20.0) << "event timing error (median |error|) under 20 ms";
  std::printf("phase |err| median %.4f, v |err| median %.4f, event |err| median %.1f ms over %zu events\n",
              median(r.phase_err), median(r.v_err), median(abs_err), abs_err.size());
}

/// Median variance_scale over the last half of a walk whose velocities get extra white noise.
double median_variance_scale(const std::shared_ptr<const GaitModel>& model, const SynthTrial& st, double extra_sd) {
  const Kinematics kin = compute_kinematics(st.trial);
  GaitEstimator est(model, EstimatorConfig{});
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n01;
  std::vector<double> scales;
  for (Eigen::Index i = 0; i < st.trial.samples(); ++i) {
    VelocitySample s = sample_at(st, kin, i);
    for (int c = 0; c < kChannels; ++c) s.z(c) += extra_sd * n01(rng);
    est.step(s);
    if (est.estimate().locked() && i > st.trial.samples() / 2) scales.push_back(est.estimate().variance_scale);
  }
  return median(scales);
}

/// GaitEstimate::variance_scale is the subject's NIS level: innovations c times larger than the
/// model's sigma^2 widen every prediction by about c (never below 1).
TEST(EstimatorSynthetic, VarianceScaleFollowsTheSubjectsNoiseLevel) {
  auto model = synthetic_model(4);
  const SynthTrial st = walk_of("noisy", 12, 30, 778);
  const double clean = median_variance_scale(model, st, 0.0);
  const double noisy = median_variance_scale(model, st, 2.0 * std::sqrt(model->sigma2()));
  std::printf("variance_scale median: clean %.2f, noisy %.2f\n", clean, noisy);
  // The extra noise adds 4 sigma^2 to the innovations; per dof of S = R + H P H' (>= sigma^2)
  // that is at most 4, and most of it while P is small.
  EXPECT_GE(clean, 1.0);
  EXPECT_LT(clean, 4.0);
  EXPECT_GT(noisy - clean, 2.0);
  EXPECT_LT(noisy - clean, 4.5);
}

/// A subject walking faster than v_max: the optimum sits on the bound (SLSQP with bounds), the
/// estimate stays finite and inside its bounds, and the conformance statistic says it does not
/// fit instead of reporting a locked, conforming estimate.
TEST(EstimatorSynthetic, WalkingFasterThanVMaxPinsVAtTheBoundAndIsFlagged) {
  auto model = synthetic_model(4);
  const SynthTrial st = walk_of("fast", 13, 20, 779);
  EstimatorConfig cfg;
  cfg.v_max = 0.8 / st.truth.stride_time_s(0);  // 20 % below the subject's stride frequency
  const Kinematics kin = compute_kinematics(st.trial);
  GaitEstimator est(model, cfg);
  int at_bound = 0, tracked = 0, flagged = 0;
  for (Eigen::Index i = 0; i < st.trial.samples(); ++i) {
    VelocitySample s = sample_at(st, kin, i);
    est.step(s);
    const GaitEstimate& e = est.estimate();
    for (int k = 0; k < e.x.size(); ++k) {
      ASSERT_TRUE(std::isfinite(e.x(k))) << "step " << i;
      ASSERT_LE(e.x(k), est.upper_bounds()(k) + 1e-9) << "step " << i << " index " << k;
      ASSERT_GE(e.x(k), est.lower_bounds()(k) - 1e-9) << "step " << i << " index " << k;
    }
    if (e.mode != EstimatorMode::Tracking) continue;
    ++tracked;
    at_bound += e.v() > cfg.v_max - 1e-6 ? 1 : 0;
    flagged += !e.conforming || e.diverged || e.reinitialized ? 1 : 0;
  }
  std::printf("tracking steps %d, v at the bound %d, flagged %d\n", tracked, at_bound, flagged);
  ASSERT_GT(tracked, 0);
  EXPECT_GT(at_bound, tracked / 2) << "the optimum is pushed against v_max";
  EXPECT_GT(flagged, 0) << "a walk the bounds cannot follow must not look conforming";
}

}  // namespace
}  // namespace gaitcast

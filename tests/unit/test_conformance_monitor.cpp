// The conformance monitor alone, on NIS sequences (docs/method.md G5, G6): the windowed
// statistic, the subject's relative limit, the adaptive noise and its variance scale, divergence.
#include <gtest/gtest.h>

#include "estimation/conformance_monitor.hpp"

namespace gaitcast {
namespace {

constexpr double kDt = 0.01;  // 100 Hz
constexpr int kDof = 6;

EstimatorConfig config() { return EstimatorConfig{}; }

// Feeds `steps` samples of NIS `level` per dof; returns the last verdict.
ConformanceVerdict feed(ConformanceMonitor& m, double level, int steps) {
  ConformanceVerdict v;
  for (int i = 0; i < steps; ++i) v = m.update(level * kDof, kDof, kDt);
  return v;
}

TEST(ConformanceMonitor, WindowedStatisticIsTheMeanNisPerDofOverTheWindow) {
  const EstimatorConfig cfg = config();
  ConformanceMonitor m(cfg);
  feed(m, 1.0, cfg.nis_window);
  // One sample of 7 per dof in a full window of 1s: the mean moves by 6 / nis_window.
  const ConformanceVerdict v = m.update(7.0 * kDof, kDof, kDt);
  EXPECT_NEAR(v.nis_window_per_dof, 1.0 + 6.0 / cfg.nis_window, 1e-12);
  // Channels left out count as fewer degrees of freedom, not as zero NIS.
  ConformanceMonitor half(cfg);
  const ConformanceVerdict h = half.update(3.0, 3, kDt);
  EXPECT_NEAR(h.nis_window_per_dof, 1.0, 1e-12);
}

TEST(ConformanceMonitor, AWellFittingSubjectConformsAtScaleOne) {
  const EstimatorConfig cfg = config();
  ConformanceMonitor m(cfg);
  const ConformanceVerdict v = feed(m, 1.0, 1000);
  EXPECT_TRUE(v.conforming);
  EXPECT_FALSE(v.adapting);
  EXPECT_FALSE(v.diverged);
  EXPECT_DOUBLE_EQ(v.variance_scale, 1.0);
}

TEST(ConformanceMonitor, VarianceScaleIsTheSubjectsOwnLevelClamped) {
  const EstimatorConfig cfg = config();
  ConformanceMonitor m(cfg);
  EXPECT_NEAR(feed(m, 3.0, 1000).variance_scale, 3.0, 1e-9);
  ConformanceMonitor far(cfg);
  EXPECT_DOUBLE_EQ(feed(far, 0.2, 1000).variance_scale, 1.0);  // never narrower than the model
}

TEST(ConformanceMonitor, AJumpAboveTheBaselineAdaptsThenBecomesTheNewBaseline) {
  EstimatorConfig cfg = config();
  ConformanceMonitor m(cfg);
  feed(m, 1.0, 1000);
  // 10x the baseline: adapting at once (as soon as the window mean crosses 3x), for adapt_max_s.
  const int window = cfg.nis_window;
  ConformanceVerdict v = feed(m, 10.0, window);
  EXPECT_TRUE(v.adapting);
  const int max_steps = static_cast<int>(cfg.adapt_max_s / kDt) + 2;
  bool stopped = false;
  for (int i = 0; i < max_steps && !stopped; ++i) stopped = !m.update(10.0 * kDof, kDof, kDt).adapting;
  EXPECT_TRUE(stopped) << "still adapting after adapt_max_s: the lasting level must become the baseline";
  v = feed(m, 10.0, 10);
  EXPECT_FALSE(v.adapting);
  EXPECT_NEAR(v.variance_scale, 10.0, 0.5);
}

TEST(ConformanceMonitor, NonConformingForDivergenceStepsDiverges) {
  const EstimatorConfig cfg = config();
  ConformanceMonitor m(cfg);
  feed(m, 1.0, 1000);
  const double high = cfg.divergence_nis_per_dof * 2.0;
  // The window mean crosses the limit after a few samples; divergence needs divergence_steps more.
  int first_nonconforming = -1, diverged_at = -1;
  for (int i = 0; i < 4 * cfg.nis_window + cfg.divergence_steps && diverged_at < 0; ++i) {
    const ConformanceVerdict v = m.update(high * kDof, kDof, kDt);
    if (!v.conforming && first_nonconforming < 0) first_nonconforming = i;
    if (v.diverged) diverged_at = i;
  }
  ASSERT_GE(first_nonconforming, 0);
  EXPECT_EQ(diverged_at - first_nonconforming, cfg.divergence_steps - 1);
}

TEST(ConformanceMonitor, TheRelativeLimitFollowsTheSubjectsOwnLevelKeptAcrossRestarts) {
  const EstimatorConfig cfg = config();
  const double limit = cfg.divergence_nis_per_dof;
  // A subject the model fits less well: conforming at 12 per dof its level grows toward 12, so the
  // limit rises to divergence_ratio x 12 = 36 > 30 (capped at divergence_ratio x limit).
  ConformanceMonitor m(cfg);
  feed(m, 12.0, 5000);
  EXPECT_NEAR(m.subject_level(), 12.0, 0.1);
  EXPECT_TRUE(feed(m, limit + 3.0, 3 * cfg.nis_window).conforming);
  // A re-initialization keeps the level; a new subject does not.
  m.restart();
  EXPECT_TRUE(feed(m, limit + 3.0, 3 * cfg.nis_window).conforming);
  m.forget_subject();
  EXPECT_EQ(m.subject_level(), 0.0);
  EXPECT_FALSE(feed(m, limit + 3.0, 3 * cfg.nis_window).conforming);
}

TEST(ConformanceMonitor, RestartWindowForgetsTheWindowAndTheNonConformingRun) {
  const EstimatorConfig cfg = config();
  ConformanceMonitor m(cfg);
  feed(m, 1.0, 1000);
  feed(m, cfg.divergence_nis_per_dof * 2.0, cfg.nis_window + cfg.divergence_steps - 2);
  m.restart_window();
  const ConformanceVerdict v = m.update(1.0 * kDof, kDof, kDt);
  EXPECT_NEAR(v.nis_window_per_dof, 1.0, 1e-12);
  EXPECT_TRUE(v.conforming);
  EXPECT_FALSE(v.diverged);
}

}  // namespace
}  // namespace gaitcast

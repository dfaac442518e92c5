// The offline learning phase end to end (paper §IV-A).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "data/synth.hpp"
#include "learning/training.hpp"

namespace gaitcast {
namespace {

Dataset synthetic_dataset(int subjects, double duration_s) {
  Dataset data;
  for (int i = 1; i <= subjects; ++i) {
    SynthConfig c;
    c.duration_s = duration_s;
    c.seed = 200 + static_cast<std::uint64_t>(i);
    Trial t = synthesize_walk(random_subject("tr" + std::to_string(i), 17), c).trial;
    data.trials.push_back(std::move(t));
  }
  return data;
}

TEST(Training, RecoversTheGeneratorsMeanCurvesAndEventTimings) {
  // Many short walks: the population mean is only as good as the number of subjects averaged.
  const Dataset data = synthetic_dataset(60, 15.0);
  TrainingReport report;
  TrainingConfig cfg;
  // The generator's ankle push-off is sharper than the 8 Hz default keeps (9 % RMS smoothing);
  // test the learning, not the filter.
  cfg.filter.cutoff_hz = 15.0;
  const GaitModel model = train_model(data, cfg, &report);
  EXPECT_EQ(model.modes(), 10);
  EXPECT_GT(report.strides_left + report.strides_right, 1000);
  EXPECT_FALSE(report.used_em);  // synthetic strides have every event
  for (GaitEvent ev : kModelledEvents) {
    EXPECT_NEAR(model.mean_event_phase(ev), synth_mean_event_timing(ev), 0.01) << to_string(ev);
  }
  // Mean normalized velocity b_j(s) against the population mean of the generator.
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.modes());
  for (Joint j : kAllJoints) {
    double ss_err = 0.0, ss_truth = 0.0;
    for (int i = 0; i < 200; ++i) {
      const double s = i / 200.0;
      const double truth = synth_population_mean_normalized_velocity(j, s);
      ss_truth += truth * truth;
      ss_err += std::pow(model.joint_value(j, s, 0, zero) - truth, 2);
    }
    // What remains is mostly subject sampling (60 subjects): measured 2.2 / 1.8 / 5.3 %.
    EXPECT_LT(std::sqrt(ss_err / ss_truth), 0.07) << to_string(j);
  }
  // Variance explained is reported and decreasing.
  const auto& ev = model.stats().explained_variance;
  for (Eigen::Index i = 1; i < ev.size(); ++i) EXPECT_LE(ev(i), ev(i - 1));
}

TEST(Training, StridesWithoutFootFlatAndHeelOffStillTrain) {
  const Dataset complete = synthetic_dataset(6, 40.0);
  Dataset data = complete;
  // FF/HO missing in every other stride pair (detection failed there): EM with missing entries.
  for (auto& t : data.trials) {
    int k = 0;
    auto& ev = t.events;
    ev.erase(std::remove_if(ev.begin(), ev.end(),
                            [&](const EventMark& e) {
                              return (e.event == GaitEvent::FF || e.event == GaitEvent::HO) && ((k++ / 2) % 2 == 0);
                            }),
             ev.end());
  }
  TrainingConfig cfg;
  cfg.strides.reject_missing_events = false;  // keep those strides
  TrainingReport report;
  const GaitModel model = train_model(data, cfg, &report);
  const GaitModel reference = train_model(complete, cfg);
  EXPECT_TRUE(report.used_em);
  EXPECT_TRUE(report.em_converged);
  EXPECT_GT(report.missing_ff, 100);
  for (GaitEvent ev : kModelledEvents) {
    EXPECT_NEAR(model.mean_event_phase(ev), reference.mean_event_phase(ev), 0.005) << to_string(ev);
  }
}

TEST(Training, DataWithoutAnEventMarksItUnavailable) {
  Dataset data = synthetic_dataset(4, 30.0);
  for (auto& t : data.trials) {
    t.events.erase(std::remove_if(t.events.begin(), t.events.end(), [](const EventMark& e) { return e.event == GaitEvent::HO; }),
                   t.events.end());
  }
  const GaitModel model = train_model(data, TrainingConfig{});
  EXPECT_FALSE(model.has_event(GaitEvent::HO));
  EXPECT_TRUE(model.has_event(GaitEvent::TO));
}

TEST(Training, RejectsBadConfigAndTooLittleData) {
  const Dataset data = synthetic_dataset(1, 5.0);
  TrainingConfig cfg;
  cfg.points = 4;
  EXPECT_THROW(train_model(data, cfg), std::invalid_argument);
  cfg = TrainingConfig{};
  cfg.modes = 40;  // more modes than strides
  EXPECT_THROW(train_model(data, cfg), std::runtime_error);
}

TEST(Training, AnUnfilterableTrialIsRejectedNotFatal) {
  Dataset data = synthetic_dataset(3, 30.0);
  // A 12 Hz trial cannot take the 8 Hz low-pass: it is reported, the others train.
  SynthConfig c;
  c.duration_s = 30;
  c.rate_hz = 12;
  data.trials.push_back(synthesize_walk(random_subject("slow", 3), c).trial);
  TrainingReport report;
  const GaitModel model = train_model(data, TrainingConfig{}, &report);
  ASSERT_EQ(report.trials_rejected.size(), 1u);
  EXPECT_GT(report.segmentation.rejected.at("trial cannot be filtered"), 0);
  EXPECT_EQ(model.modes(), 10);
}

/// The real-data check of issue 2: mean timings within ±0.02 of the data's own means.
TEST(Training, CmuWalkMeanEventTimings) {
  const std::string dir = std::string(GAITCAST_SHARED_DIR) + "/data/cmu-walk";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << dir << " not found: skipping real-data test";
  const Dataset data = load_dataset({dir});
  TrainingReport report;
  const GaitModel model = train_model(data, TrainingConfig{}, &report);
  EXPECT_EQ(report.strides_left + report.strides_right, 229);
  EXPECT_NEAR(model.mean_event_phase(GaitEvent::FF), 0.133, 0.02);
  EXPECT_NEAR(model.mean_event_phase(GaitEvent::HO), 0.426, 0.02);
  EXPECT_NEAR(model.mean_event_phase(GaitEvent::TO), 0.646, 0.02);
}

}  // namespace
}  // namespace gaitcast

// Calibrated uncertainty (docs/method.md G10) on synthetic subjects with known truth: the factors
// learned by cross-validation make 95 % intervals cover 0.90-0.98 on subjects never trained on
// (both bounds: inflated sigmas fail as surely as optimistic ones), and they survive the model file.
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "data/synth.hpp"
#include "model/model_io.hpp"
#include "trial_fixtures.hpp"
#include "validation/calibration.hpp"
#include "validation/report.hpp"
#include "validation/validation.hpp"

namespace gaitcast::validation {
namespace {

Dataset synthetic(const test::TempFolder& dir, const std::string& prefix, int subjects, std::uint64_t seed) {
  for (int i = 0; i < subjects; ++i) {
    SynthConfig cfg;
    cfg.duration_s = 30.0;
    cfg.seed = seed + static_cast<std::uint64_t>(i);
    write_synth_trial(synthesize_walk(random_subject(prefix + std::to_string(i), seed + 17 * i), cfg), dir.path().string());
  }
  return load_dataset({dir.path().string()});
}

struct Coverages {
  double angle, velocity, events;
};

Coverages held_out_coverage(const Dataset& data, const GaitModel& model) {
  ValidationConfig cfg;
  cfg.jobs = 2;
  const nlohmann::json m = metrics_json(run_fixed_model(data, std::make_shared<const GaitModel>(model), cfg));
  const auto& c = m["interval_coverage_95"];
  return {c["angle"].get<double>(), c["velocity"].get<double>(), c["events"].get<double>()};
}

TEST(Calibration, HeldOutCoverageWithinBothBounds) {
  const test::TempFolder train_dir, test_dir;
  const Dataset train = synthetic(train_dir, "popA", 6, 100);
  const Dataset test = synthetic(test_dir, "newB", 3, 900);
  TrainingConfig tc;
  tc.modes = 4;
  const GaitModel raw = train_model(train, tc);
  CalibrationConfig cc;
  cc.folds = 6;  // one subject per fold: the folds' models are nearly as good as the final one
  cc.jobs = 2;
  const CalibrationResult cal = calibrate_uncertainty(train, tc, TrialRunConfig{}, cc);
  ASSERT_TRUE(cal.factors.calibrated()) << cal.skipped;
  EXPECT_EQ(cal.factors.folds, 6);
  const GaitModel model = raw.with_calibration(cal.factors);
  const Coverages before = held_out_coverage(test, raw), after = held_out_coverage(test, model);
  std::printf("factors angle %.2f velocity %.2f IC %.2f TO %.2f; coverage before %.3f/%.3f/%.3f after %.3f/%.3f/%.3f\n",
              cal.factors.angle, cal.factors.velocity, cal.factors.event[0], cal.factors.event[3], before.angle,
              before.velocity, before.events, after.angle, after.velocity, after.events);
  for (double c : {after.angle, after.velocity, after.events}) {
    EXPECT_GE(c, 0.90);
    EXPECT_LE(c, 0.98);
  }
  // Twice the calibrated sigmas cover nearly everything: the upper bound is what catches it.
  UncertaintyCalibration wide = cal.factors;
  wide.angle *= 2;
  wide.velocity *= 2;
  for (double& f : wide.event) f *= 2;
  const Coverages inflated = held_out_coverage(test, raw.with_calibration(wide));
  EXPECT_GT(inflated.angle, 0.98);
  EXPECT_GT(inflated.events, 0.98);
}

TEST(Calibration, SurvivesTheModelFileAndRefusesBadFactors) {
  const test::TempFolder dir;
  const Dataset train = synthetic(dir, "popC", 2, 7);
  TrainingConfig tc;
  tc.modes = 2;
  UncertaintyCalibration c;
  c.angle = 1.5;
  c.velocity = 1.25;
  c.event = {3.0, 1.1, 2.5, 1.2};
  c.folds = 5;
  c.samples = 1234;
  const GaitModel m = train_model(train, tc).with_calibration(c);
  const GaitModel back = model_from_json(model_to_json(m));
  EXPECT_EQ(back.calibration().folds, 5);
  EXPECT_DOUBLE_EQ(back.calibration().angle, 1.5);
  EXPECT_DOUBLE_EQ(back.calibration().event[2], 2.5);
  EXPECT_EQ(back.calibration().samples, 1234);
  EXPECT_FALSE(back.mean_only().calibration().calibrated());
  c.event[1] = 0.0;
  EXPECT_THROW(m.with_calibration(c), std::invalid_argument);
  std::string text = model_to_json(m);
  text.replace(text.find("\"angle_std_scale\""), 17, "\"angle_std_scalX\"");
  EXPECT_THROW(model_from_json(text), ModelFormatError);
  // Fewer than two subjects: nothing to cross-validate, said so, factors stay 1.
  const Dataset one = subset(train, {0});
  const CalibrationResult r = calibrate_uncertainty(one, tc, TrialRunConfig{}, CalibrationConfig{});
  EXPECT_FALSE(r.factors.calibrated());
  EXPECT_FALSE(r.skipped.empty());
}

}  // namespace
}  // namespace gaitcast::validation

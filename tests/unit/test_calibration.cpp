// Calibrated uncertainty (docs/method.md G10) on synthetic subjects with known truth: the factors
// learned by cross-validation make 95 % intervals cover 0.90-0.98 on subjects never trained on
// (both bounds: inflated sigmas fail as surely as optimistic ones), and they survive the model file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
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
  c.event_folds = "data set";
  c.event_sensor = "IC,TO, delay 10 ms, jitter 5 ms, miss 0.05, false 0 Hz";
  const GaitModel m = train_model(train, tc).with_calibration(c);
  const GaitModel back = model_from_json(model_to_json(m));
  EXPECT_EQ(back.calibration().event_folds, "data set");  // G14: how the factors were learned
  EXPECT_EQ(back.calibration().event_sensor, c.event_sensor);
  {  // a file from before G14 has neither key: it loads, with the conditions unknown (empty)
    nlohmann::json old = nlohmann::json::parse(model_to_json(m));
    old["calibration"].erase("event_folds");
    old["calibration"].erase("event_sensor");
    const GaitModel prior = model_from_json(old.dump());
    EXPECT_TRUE(prior.calibration().event_folds.empty() && prior.calibration().event_sensor.empty());
    old["calibration"]["event_sensor"] = 5;
    EXPECT_THROW(model_from_json(old.dump()), ModelFormatError);
    old["calibration"]["event_sensor"] = "IC\x1b[2J";  // a terminal escape for model-info to print
    EXPECT_THROW(model_from_json(old.dump()), ModelFormatError);
    old["calibration"]["event_sensor"] = std::string(201, 'x');
    EXPECT_THROW(model_from_json(old.dump()), ModelFormatError);
  }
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


// G14: three synthetic labs that define FF and HO differently (each lab's marks a constant apart,
// as a marker-speed rule and a force threshold would be). Calibrated on two labs with folds that
// hold out a lab, the event intervals must cover the third; angles keep the subject folds.
void shift_lab_events(Dataset& data, const std::string& folder, double shift_s) {
  for (Trial& t : data.trials) {
    if (std::filesystem::path(t.path).parent_path() != std::filesystem::path(folder)) continue;
    for (EventMark& e : t.events)
      if (e.event == GaitEvent::FF || e.event == GaitEvent::HO) e.time_s += shift_s;
  }
}

Dataset synthetic_lab(const test::TempFolder& dir, const std::string& prefix, int subjects, std::uint64_t seed,
                      double shift_s) {
  for (int i = 0; i < subjects; ++i) {
    SynthConfig cfg;
    cfg.duration_s = 20.0;
    cfg.seed = seed + static_cast<std::uint64_t>(i);
    write_synth_trial(synthesize_walk(random_subject(prefix + std::to_string(i), seed + 17 * i), cfg), dir.path().string());
  }
  Dataset d = load_dataset({dir.path().string()});
  shift_lab_events(d, dir.path().string(), shift_s);
  return d;
}

double ff_ho_coverage(const Dataset& data, const GaitModel& model) {
  ValidationConfig cfg;
  cfg.jobs = 2;
  const ValidationResult r = run_fixed_model(data, std::make_shared<const GaitModel>(model), cfg);
  Coverage c;
  for (const EventError& e : r.latent.main.events[static_cast<std::size_t>(cfg.run.predictor.rule)])
    if (e.event == GaitEvent::FF || e.event == GaitEvent::HO) c.add(e.predicted_s - e.t_event_s, e.std_s);
  EXPECT_GT(c.n, 40);
  return c.fraction();
}

TEST(Calibration, EventFactorsFromFoldsThatHoldOutADataSet) {
  const test::TempFolder lab_a, lab_b, lab_c;
  const double shift_b = 0.06, shift_c = -0.03;  // lab C is as far from A+B's mean as A is from B
  Dataset train = synthetic_lab(lab_a, "labA", 3, 300, 0.0);
  const Dataset b = synthetic_lab(lab_b, "labB", 3, 500, shift_b);
  train.trials.insert(train.trials.end(), b.trials.begin(), b.trials.end());
  const Dataset test = synthetic_lab(lab_c, "labC", 2, 700, shift_c);
  TrainingConfig tc;
  tc.modes = 3;
  const GaitModel raw = train_model(train, tc);
  CalibrationConfig cc;
  cc.jobs = 2;
  const CalibrationResult by_set = calibrate_uncertainty(train, tc, TrialRunConfig{}, cc);
  cc.by_data_set = false;
  const CalibrationResult by_subject = calibrate_uncertainty(train, tc, TrialRunConfig{}, cc);
  ASSERT_TRUE(by_set.factors.calibrated() && by_subject.factors.calibrated());
  EXPECT_EQ(by_set.events_grouped_by, "data set");
  EXPECT_EQ(by_set.factors.event_folds, "data set");
  EXPECT_TRUE(by_set.factors.event_sensor.empty());  // no sensor in these folds
  EXPECT_EQ(by_subject.events_grouped_by, "subject");
  // Angles and velocities keep the subject folds (G10) either way.
  EXPECT_DOUBLE_EQ(by_set.factors.angle, by_subject.factors.angle);
  EXPECT_DOUBLE_EQ(by_set.factors.velocity, by_subject.factors.velocity);
  const double cov_set = ff_ho_coverage(test, raw.with_calibration(by_set.factors));
  const double cov_subject = ff_ho_coverage(test, raw.with_calibration(by_subject.factors));
  std::printf("FF/HO factors by data set %.2f/%.2f, by subject %.2f/%.2f; lab C coverage %.3f vs %.3f\n",
              by_set.factors.event[1], by_set.factors.event[2], by_subject.factors.event[1],
              by_subject.factors.event[2], cov_set, cov_subject);
  EXPECT_GE(cov_set, 0.90);
  // The event factors come from other folds than the subject folds' (on these synthetic labs both
  // cover lab C: subject folds see the A/B spread through the held-out subject's lab-mates' absence).
  EXPECT_NE(by_set.factors.event[1], by_subject.factors.event[1]);
  EXPECT_NE(by_set.factors.event[2], by_subject.factors.event[2]);
  // One folder: nothing to hold out but subjects.
  cc.by_data_set = true;
  const Dataset a_only = load_dataset({lab_a.path().string()});
  EXPECT_EQ(calibrate_uncertainty(a_only, tc, TrialRunConfig{}, cc).events_grouped_by, "subject");
}

// G14a: a training lab that marks no FF/HO (as schreiber2019) leaves the data-set folds without
// FF/HO errors. Those factors are then the subject folds' times the lab ratio IC and TO show, not 1.
TEST(Calibration, AKindNoHeldOutLabMarksBorrowsTheOtherKindsLabRatio) {
  const test::TempFolder lab_a, lab_b;
  Dataset train = synthetic_lab(lab_a, "labA", 3, 300, 0.0);
  Dataset b = synthetic_lab(lab_b, "labB", 3, 500, 0.0);
  for (Trial& t : b.trials)
    t.events.erase(std::remove_if(t.events.begin(), t.events.end(),
                                  [](const EventMark& e) { return e.event == GaitEvent::FF || e.event == GaitEvent::HO; }),
                   t.events.end());
  train.trials.insert(train.trials.end(), b.trials.begin(), b.trials.end());
  TrainingConfig tc;
  tc.modes = 3;
  tc.points = 10;  // the missing FF/HO take PPCA's EM path: keep it small (the sanitizer builds run this too)
  CalibrationConfig cc;
  cc.jobs = 2;
  const CalibrationResult by_set = calibrate_uncertainty(train, tc, TrialRunConfig{}, cc);
  cc.by_data_set = false;
  const CalibrationResult by_subject = calibrate_uncertainty(train, tc, TrialRunConfig{}, cc);
  ASSERT_EQ(by_set.events_grouped_by, "data set");
  const auto i = [](GaitEvent e) { return static_cast<std::size_t>(e); };
  ASSERT_LT(by_set.events[i(GaitEvent::FF)].n, cc.min_samples);
  ASSERT_GE(by_subject.events[i(GaitEvent::FF)].n, cc.min_samples);
  ASSERT_GE(by_set.events[i(GaitEvent::IC)].n, cc.min_samples);
  EXPECT_EQ(by_set.events_filled, (std::vector<GaitEvent>{GaitEvent::FF, GaitEvent::HO}));
  EXPECT_TRUE(by_subject.events_filled.empty());
  const auto& fs = by_set.factors.event;
  const auto& fu = by_subject.factors.event;
  const double ratio = std::sqrt(fs[i(GaitEvent::IC)] / fu[i(GaitEvent::IC)] * fs[i(GaitEvent::TO)] / fu[i(GaitEvent::TO)]);
  for (GaitEvent e : {GaitEvent::FF, GaitEvent::HO})
    EXPECT_NEAR(fs[i(e)], std::clamp(fu[i(e)] * ratio, cc.min_factor, cc.max_factor), 1e-9) << to_string(e);
}

// G14b: with a foot sensor the event sigma is fused with the sensor's forecast and does not scale
// with the factor, so the factors are corrected on a second pass of the same folds: with them
// applied, those folds' event intervals cover 0.95 (within the histogram's and the fusion's slack).
TEST(Calibration, WithAFootSensorTheFactorsHoldOnTheFoldsTheyWereLearnedOn) {
  const test::TempFolder lab_a, lab_b;
  Dataset train = synthetic_lab(lab_a, "labA", 3, 300, 0.0);
  const Dataset b = synthetic_lab(lab_b, "labB", 3, 500, 0.04);
  train.trials.insert(train.trials.end(), b.trials.begin(), b.trials.end());
  TrainingConfig tc;
  tc.modes = 3;
  TrialRunConfig run;
  run.event_sensor.events = {GaitEvent::IC, GaitEvent::TO};
  run.event_sensor.delay_s = 0.01;
  run.event_sensor.jitter_s = 0.005;
  CalibrationConfig cc;
  cc.jobs = 2;
  const CalibrationResult r = calibrate_uncertainty(train, tc, run, cc);
  ASSERT_TRUE(r.factors.calibrated());
  const auto after = event_fold_coverage(train, tc, run, cc, r.factors);
  for (GaitEvent e : {GaitEvent::IC, GaitEvent::TO}) {
    const auto i = static_cast<std::size_t>(e);
    ASSERT_GE(r.events_applied[i].n, cc.min_samples) << to_string(e);
    std::printf("%s: coverage %.3f with the first factors, %.3f with the corrected ones (factor %.2f)\n", to_string(e),
                r.events_applied[i].fraction(), after[i].fraction(), r.factors.event[i]);
    EXPECT_NEAR(after[i].fraction(), 0.95, 0.03) << to_string(e);
  }
  // Without a sensor the sigma scales with the factor: no second pass.
  const CalibrationResult plain = calibrate_uncertainty(train, tc, TrialRunConfig{}, cc);
  EXPECT_EQ(plain.events_applied[0].n, 0);
}

}  // namespace
}  // namespace gaitcast::validation

// Offline personalization (docs/method.md G40, G41): a synthetic subject whose gait lies outside
// the synthetic population the generic model was trained on is adapted from ~15 strides of the
// start of a walk; on a LATER walk of that subject (never seen by adapt) the adapted model must
// predict TO/HO and the joint angles better than the generic one. Needs no ../shared.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <utility>
#include <vector>

#include "adaptation_fixtures.hpp"
#include "model/model_io.hpp"
#include "validation/validation.hpp"

namespace gaitcast {
namespace {

using namespace adaptation_test;
using validation::ModelRun;
using validation::Signal;

double median_abs_event_error_ms(const ModelRun& run, GaitEvent ev) {
  std::vector<double> e = run.main.event_errors_ms(static_cast<int>(EventRule::Grace), ev);
  for (double& x : e) x = std::abs(x);
  if (e.empty()) return std::nan("");
  std::nth_element(e.begin(), e.begin() + static_cast<long>(e.size() / 2), e.end());
  return e[e.size() / 2];
}

/// RMS over joints of the angle prediction error (% of range) at 50 % of the stride ahead.
double angle_rms_pct(const ModelRun& run) {
  double sum = 0.0;
  for (Joint j : kAllJoints) {
    const auto& m = run.main.trajectory.at(j, Signal::Angle, 1);
    sum += m.mean() * m.mean() + m.std() * m.std();
  }
  return std::sqrt(sum / kJointsPerLeg);
}

ModelRun score(const Dataset& data, const GaitModel& model) {
  validation::ValidationConfig cfg;
  cfg.jobs = 2;
  return validation::run_fixed_model(data, std::make_shared<const GaitModel>(model), cfg).latent;
}

TEST(Adaptation, UnusualSubjectIsPredictedBetterOnLaterWalking) {
  const GaitModel& generic = generic_model();
  const SynthTrial calib = synthesize_walk(unusual_subject(), walk_config(kCalibrationS, 21, "calib"));
  Dataset person;
  person.trials.push_back(calib.trial);
  AdaptationReport rep;
  const GaitModel adapted = adapt_model(generic, {}, person, AdaptationConfig{}, &rep);
  ASSERT_GE(rep.strides(), 12) << rep.summary();
  ASSERT_LE(rep.strides(), 20) << rep.summary();

  Dataset later;  // another walk of the same subject, after the calibration one
  later.trials.push_back(synthesize_walk(unusual_subject(), walk_config(40.0, 22, "later")).trial);
  // The control isolates the mean update: the generic model with the adapted (larger) sigma^2,
  // which alone already helps an estimator whose model is overconfident for this subject.
  const GaitModel control(generic.hyperparameters(), generic.joint_coefficients(), generic.event_modes(),
                          generic.event_mean(), generic.event_available(), adapted.sigma2(), generic.stats(),
                          generic.provenance());
  const ModelRun g = score(later, generic), a = score(later, adapted), c = score(later, control);
  const double c_to = median_abs_event_error_ms(c, GaitEvent::TO), c_ho = median_abs_event_error_ms(c, GaitEvent::HO);
  std::printf("generic with the adapted sigma2: TO %.1f ms, HO %.1f ms, angle %.2f %%, phase %.2f %%\n", c_to, c_ho,
              angle_rms_pct(c), c.main.phase_rmse_pct());
  const double g_to = median_abs_event_error_ms(g, GaitEvent::TO), a_to = median_abs_event_error_ms(a, GaitEvent::TO);
  const double g_ho = median_abs_event_error_ms(g, GaitEvent::HO), a_ho = median_abs_event_error_ms(a, GaitEvent::HO);
  const double g_ang = angle_rms_pct(g), a_ang = angle_rms_pct(a);
  std::printf("generic: TO %.1f ms, HO %.1f ms, angle %.2f %%, phase %.2f %%\n", g_to, g_ho, g_ang,
              g.main.phase_rmse_pct());
  std::printf("adapted: TO %.1f ms, HO %.1f ms, angle %.2f %%, phase %.2f %%\n%s\n", a_to, a_ho, a_ang,
              a.main.phase_rmse_pct(), rep.summary().c_str());
  EXPECT_LT(a_to, 0.7 * g_to);
  EXPECT_LT(a_ho, 0.7 * g_ho);
  EXPECT_LT(a_ang, 0.9 * g_ang);
  EXPECT_LE(a.main.phase_rmse_pct(), g.main.phase_rmse_pct() * 1.05);
  // G40a alone (the latent offset left in x*) is barely better than the control here: the
  // subject differs mostly along the population's modes, which only G40b moves into b.
  AdaptationConfig g7a_only;
  g7a_only.recenter_latent = false;
  const ModelRun r = score(later, adapt_model(generic, {}, person, g7a_only));
  const double r_to = median_abs_event_error_ms(r, GaitEvent::TO), r_ho = median_abs_event_error_ms(r, GaitEvent::HO);
  std::printf("G40a only: TO %.1f ms, HO %.1f ms, angle %.2f %%\n", r_to, r_ho, angle_rms_pct(r));
  EXPECT_LT(a_to, 0.7 * r_to);
  EXPECT_LT(a_ho, 0.7 * r_ho);
  EXPECT_LT(a_to, 0.8 * c_to);
  EXPECT_LT(a_ho, 0.8 * c_ho);
  EXPECT_LT(a_ang, 0.9 * angle_rms_pct(c));
  EXPECT_GE(adapted.sigma2(), generic.sigma2());  // G40c: never more certain than the prior
}

TEST(Adaptation, MeanMovesToThePersonByThePriorWeight) {
  const GaitModel& generic = generic_model();
  const SynthTrial calib = synthesize_walk(unusual_subject(), walk_config(kCalibrationS, 21, "calib"));
  Dataset person;
  person.trials.push_back(calib.trial);
  // The person's observed TO fraction: the mean over the strides adapt uses.
  TrainingReport tr;
  const StrideMatrix sm = build_stride_matrix(person, training_config_of(generic), tr);
  double to_sum = 0.0;
  for (const Stride& s : sm.strides) to_sum += *s.s_to;
  const double n = static_cast<double>(sm.strides.size()), to_person = to_sum / n;
  const double to_generic = generic.mean_event_phase(GaitEvent::TO);
  ASSERT_GT(std::abs(to_person - to_generic), 0.02) << "the test subject must differ from the population";

  AdaptationConfig only_data;
  only_data.prior_strides = 0.0;
  const GaitModel a0 = adapt_model(generic, {}, person, only_data);
  EXPECT_NEAR(a0.mean_event_phase(GaitEvent::TO), to_person, 1e-9);  // eq. G40b with n0 = 0

  AdaptationConfig cfg;
  cfg.prior_strides = 10.0;
  const GaitModel a10 = adapt_model(generic, {}, person, cfg);
  EXPECT_NEAR(a10.mean_event_phase(GaitEvent::TO), (10.0 * to_generic + n * to_person) / (10.0 + n), 1e-9);

  cfg.prior_strides = 1e6;  // all prior: the generic mean, H and sigma^2 unchanged
  const GaitModel big = adapt_model(generic, {}, person, cfg);
  EXPECT_NEAR(big.mean_event_phase(GaitEvent::TO), to_generic, 1e-4);
  EXPECT_LT((big.joint_coefficients() - generic.joint_coefficients()).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_NEAR(big.sigma2(), generic.sigma2(), 1e-3 * generic.sigma2());
  EXPECT_EQ(big.event_modes(), generic.event_modes());
}

TEST(Adaptation, SigmaNeverDropsBelowTheGenericOne) {
  // A population member fits the generic modes as well as the training set did: its own
  // residual variance is at or below sigma^2, and G40c keeps the generic value.
  const GaitModel& generic = generic_model();
  Dataset person;
  SynthConfig quiet = walk_config(kCalibrationS, 21, "calib");
  quiet.noise_deg = 0.0;
  person.trials.push_back(synthesize_walk(population_subject(3), quiet).trial);
  AdaptationConfig cfg;
  cfg.prior_strides = 0.0;  // the person's strides alone would give sigma2_data
  AdaptationReport rep;
  const GaitModel a = adapt_model(generic, {}, person, cfg, &rep);
  ASSERT_LT(rep.sigma2_data, generic.sigma2()) << rep.summary();
  EXPECT_DOUBLE_EQ(a.sigma2(), generic.sigma2());
}

TEST(Adaptation, WithoutRecenteringOnlyTheOutOfSpanPartMoves) {
  // eq. G40a alone: sum(y_i - H E[x*_i]) leaves the person's latent offset in x*, so TO moves
  // less than with G40b (recentred), which takes the whole mean.
  const GaitModel& generic = generic_model();
  Dataset person;
  person.trials.push_back(synthesize_walk(unusual_subject(), walk_config(kCalibrationS, 21, "calib")).trial);
  AdaptationConfig a, b;
  a.recenter_latent = false;
  const double to0 = generic.mean_event_phase(GaitEvent::TO);
  const double moved_a = std::abs(adapt_model(generic, {}, person, a).mean_event_phase(GaitEvent::TO) - to0);
  const double moved_b = std::abs(adapt_model(generic, {}, person, b).mean_event_phase(GaitEvent::TO) - to0);
  EXPECT_LT(moved_a, 0.5 * moved_b);
}

TEST(Adaptation, ProvenanceRoundTripsThroughTheModelFile) {
  const GaitModel& generic = generic_model();
  Dataset person;
  person.trials.push_back(synthesize_walk(unusual_subject(), walk_config(kCalibrationS, 21, "calib")).trial);
  const GaitModel adapted = adapt_model(generic, {"generic.json", "abc123"}, person, AdaptationConfig{});
  const GaitModel back = model_from_json(model_to_json(adapted));
  ASSERT_TRUE(back.provenance().adapted_from.has_value());
  const ModelAdaptation& ad = *back.provenance().adapted_from;
  EXPECT_EQ(ad.base_model, "generic.json");
  EXPECT_EQ(ad.base_model_sha256, "abc123");
  EXPECT_EQ(ad.strides, back.provenance().strides_used);
  EXPECT_DOUBLE_EQ(ad.prior_strides, 10.0);
  EXPECT_DOUBLE_EQ(ad.base_sigma2, generic.sigma2());
  EXPECT_EQ(back.provenance().solver, "map-adapted");
  EXPECT_FALSE(model_from_json(model_to_json(generic)).provenance().adapted_from.has_value());
  EXPECT_FALSE(adapted.calibration().calibrated());

  // The generic model's G10 uncertainty factors carry over (nothing here can re-learn them).
  UncertaintyCalibration cal;
  cal.angle = 1.4;
  cal.event = {1.1, 1.2, 1.3, 1.5};
  cal.folds = 5;
  const GaitModel calibrated = generic.with_calibration(cal);
  const GaitModel adapted_cal = model_from_json(model_to_json(adapt_model(calibrated, {}, person, AdaptationConfig{})));
  EXPECT_EQ(adapted_cal.calibration().folds, 5);
  EXPECT_DOUBLE_EQ(adapted_cal.calibration().angle, 1.4);
  EXPECT_DOUBLE_EQ(adapted_cal.calibration().event[3], 1.5);

  // A damaged record is a format error naming the field, never a half-read model.
  for (const auto& [key, value] : std::vector<std::pair<std::string, nlohmann::json>>{
           {"strides", "many"}, {"prior_strides", nullptr}, {"sha256", 7}}) {
    nlohmann::json j = nlohmann::json::parse(model_to_json(adapted));
    j["provenance"]["adapted_from"][key] = value;
    EXPECT_THROW(model_from_json(j.dump()), ModelFormatError) << key;
  }
  nlohmann::json j = nlohmann::json::parse(model_to_json(adapted));
  j["provenance"]["adapted_from"] = 3;
  EXPECT_THROW(model_from_json(j.dump()), ModelFormatError);
}

TEST(Adaptation, BadInputIsRejectedWithAReason) {
  const GaitModel& generic = generic_model();
  const SynthTrial calib = synthesize_walk(unusual_subject(), walk_config(kCalibrationS, 21, "calib"));
  auto message = [&](const Dataset& d, const AdaptationConfig& cfg = {}) -> std::string {
    try {
      adapt_model(generic, {}, d, cfg);
    } catch (const AdaptationError& e) {
      return e.what();
    }
    return "";
  };
  Dataset none;
  none.trials.push_back(calib.trial);
  AdaptationConfig impossible;
  impossible.strides.min_stride_s = 2.4;  // every stride out of range
  EXPECT_NE(message(none, impossible).find("no usable stride"), std::string::npos);

  Dataset flipped = none;  // knee extension positive (OpenSim gait2354 convention)
  for (int leg = 0; leg < kLegs; ++leg) flipped.trials[0].angles_rad.col(channel(Leg(leg), Joint::Knee)) *= -1.0;
  EXPECT_NE(message(flipped).find("sign convention"), std::string::npos) << message(flipped);

  Dataset swapped = none;  // hip and knee columns exchanged
  for (int leg = 0; leg < kLegs; ++leg) {
    const int h = channel(Leg(leg), Joint::Hip), k = channel(Leg(leg), Joint::Knee);
    swapped.trials[0].angles_rad.col(h).swap(swapped.trials[0].angles_rad.col(k));
  }
  EXPECT_NE(message(swapped).find("another order"), std::string::npos) << message(swapped);
  AdaptationConfig unchecked;
  unchecked.min_joint_correlation = -1.0;  // G41 off: the caller takes responsibility
  EXPECT_EQ(message(flipped, unchecked), "");
  EXPECT_EQ(message(swapped, unchecked), "");

  AdaptationConfig negative;
  negative.prior_strides = -1.0;
  EXPECT_THROW(adapt_model(generic, {}, none, negative), std::invalid_argument);
  EXPECT_THROW(trial_head(calib.trial, 0.0), AdaptationError);
}

}  // namespace
}  // namespace gaitcast

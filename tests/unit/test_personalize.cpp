// `gaitcast validate --protocol personalize`: each trial's first calibration_walk_s adapt the model
// (docs/method.md G40) and only the rest is scored; fixed-model with the same calibration_walk_s
// scores the same part with the generic model. Synthetic, no ../shared.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "adaptation_fixtures.hpp"
#include "validation/report.hpp"
#include "validation/validation.hpp"

namespace gaitcast::validation {
namespace {

using namespace adaptation_test;

constexpr int kGrace = static_cast<int>(EventRule::Grace);

double median_abs(std::vector<double> e) {
  for (double& x : e) x = std::abs(x);
  std::nth_element(e.begin(), e.begin() + static_cast<long>(e.size() / 2), e.end());
  return e[e.size() / 2];
}

ValidationConfig personalize_config() {
  ValidationConfig cfg;
  cfg.jobs = 2;
  cfg.calibration_walk_s = kCalibrationS;
  return cfg;
}

Dataset one_walk(double seconds) {
  Dataset d;
  d.trials.push_back(synthesize_walk(unusual_subject(), walk_config(seconds, 21, "walk")).trial);
  return d;
}

TEST(Personalize, ScoresOnlyAfterCalibrationAndBeatsTheGenericModel) {
  const Dataset data = one_walk(40.0);
  const double t_cal = data.trials[0].time_s(0) + kCalibrationS;
  const ValidationConfig cfg = personalize_config();
  const ValidationResult p = run_personalized(data, generic_model(), {"generic.json", "00"}, cfg);
  const ValidationResult g = run_fixed_model(data, std::make_shared<const GaitModel>(generic_model()), cfg);
  for (const ValidationResult* r : {&p, &g}) {
    ASSERT_GT(r->latent.main.instants, 1000);
    EXPECT_GT(r->latent.excluded.at("instants_in_calibration_walk"), 900);
    EXPECT_GT(r->latent.excluded.at("events_in_calibration_walk"), 30);
    for (const InstantRecord& rec : r->instants) EXPECT_GE(rec.t_s, t_cal);
    for (const EventError& e : r->latent.main.events[kGrace]) {
      EXPECT_GE(e.t_query_s, t_cal);
      EXPECT_GE(e.t_event_s - kEventLeadS, t_cal);
    }
    const nlohmann::json m = metrics_json(*r);
    EXPECT_DOUBLE_EQ(m["config"]["calibration_walk_s"].get<double>(), kCalibrationS);
  }
  EXPECT_EQ(metrics_json(p)["protocol"], "personalize");
  for (GaitEvent ev : {GaitEvent::TO, GaitEvent::HO}) {
    const double gp = median_abs(g.latent.main.event_errors_ms(kGrace, ev));
    const double pp = median_abs(p.latent.main.event_errors_ms(kGrace, ev));
    std::printf("%s: generic %.1f ms, personalized %.1f ms\n", to_string(ev), gp, pp);
    EXPECT_LT(pp, 0.7 * gp) << to_string(ev);
  }
  EXPECT_LT(p.latent.main.phase_rmse_pct(), g.latent.main.phase_rmse_pct());
}

TEST(Personalize, TrialThatCannotAdaptIsCountedNotFatal) {
  Dataset data = one_walk(30.0);
  data.trials.push_back(one_walk(30.0).trials[0]);
  data.trials[1].trial_name = "target_flipped";
  for (int leg = 0; leg < kLegs; ++leg) data.trials[1].angles_rad.col(channel(Leg(leg), Joint::Knee)) *= -1.0;
  const ValidationResult r = run_personalized(data, generic_model(), {}, personalize_config());
  EXPECT_EQ(r.data_excluded.at("trials_adaptation_failed"), 1);
  EXPECT_NE(r.trials[1].failure.find("sign convention"), std::string::npos) << r.trials[1].failure;
  EXPECT_TRUE(r.trials[0].failure.empty());
  EXPECT_GT(r.latent.main.instants, 500);
  ValidationConfig none = personalize_config();
  none.calibration_walk_s = 0.0;
  EXPECT_THROW(run_personalized(data, generic_model(), {}, none), std::invalid_argument);
}

}  // namespace
}  // namespace gaitcast::validation

// A person's event timing learned from their calibration walk (docs/method.md G42): a sensor or
// lab that marks every event 40 ms later than the truth the model learned from is found as that
// shift in cycles; a personal model carries it into the estimator, through its file, and back to
// the prior on reset. Synthetic, no ../shared.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "adaptation_fixtures.hpp"
#include "estimation/estimator.hpp"
#include "learning/adaptation.hpp"
#include "model/model_io.hpp"
#include "validation/subject_timing.hpp"

namespace gaitcast::validation {
namespace {

using namespace adaptation_test;

Dataset walk(double late_s) {
  Dataset d;
  d.trials.push_back(trial_head(synthesize_walk(unusual_subject(), walk_config(30.0, 21, "walk")).trial, kCalibrationS));
  for (EventMark& e : d.trials[0].events) e.time_s += late_s;
  return d;
}

TEST(SubjectTiming, EventsMarkedLateAreLearnedAsThatShiftInCycles) {
  const GaitModel& model = generic_model();
  const SubjectTiming on_time = learn_subject_timing(model, walk(0.0), TrialRunConfig{});
  const SubjectTiming late = learn_subject_timing(model, walk(0.04), TrialRunConfig{});
  const Eigen::VectorXd T = synthesize_walk(unusual_subject(), walk_config(30.0, 21, "walk")).truth.stride_time_s;
  const double stride_s = T.head(static_cast<Eigen::Index>(kCalibrationS * 100)).mean();
  for (std::size_t l = 0; l < 2; ++l)
    for (GaitEvent ev : kAllEvents) {
      const auto k = static_cast<std::size_t>(ev);
      EXPECT_GE(late.events[l][k], 5) << to_string(ev);
      EXPECT_NEAR(late.offset[l][k] - on_time.offset[l][k], 0.04 / stride_s, 0.01) << to_string(ev) << " leg " << l;
    }
}

TEST(SubjectTiming, APersonalModelStartsTheEstimatorAtItsTimingAndKeepsItThroughItsFile) {
  const GaitModel& model = generic_model();
  const SubjectTiming t = learn_subject_timing(model, walk(0.04), TrialRunConfig{});
  const GaitModel personal = model_from_json(model_to_json(model.with_subject_timing(t)));
  ASSERT_TRUE(personal.subject_timing().known());
  EXPECT_EQ(personal.subject_timing().events, t.events);
  GaitEstimator est(std::make_shared<const GaitModel>(personal), EstimatorConfig{});
  for (std::size_t l = 0; l < 2; ++l)
    for (std::size_t k = 0; k < 4; ++k) EXPECT_DOUBLE_EQ(est.estimate().event_phase_offset[l][k], t.offset[l][k]);
  est.observe_event({0.0, Leg::Left, GaitEvent::IC});  // not tracking: nothing learned
  est.reset();
  EXPECT_DOUBLE_EQ(est.estimate().event_phase_offset[0][0], t.offset[0][0]);
  // A generic model has none; a bad timing is refused, in code and in the file.
  EXPECT_FALSE(model.subject_timing().known());
  SubjectTiming bad = t;
  bad.offset[1][3] = 0.6;
  EXPECT_THROW(model.with_subject_timing(bad), std::invalid_argument);
  bad = SubjectTiming{};
  bad.offset[0][0] = 0.01;  // an offset resting on no events
  EXPECT_THROW(model.with_subject_timing(bad), std::invalid_argument);
  std::string text = model_to_json(personal);
  text.replace(text.find("\"offset_cycles\""), 15, "\"offset_cycleX\"");
  EXPECT_THROW(model_from_json(text), ModelFormatError);
}

}  // namespace
}  // namespace gaitcast::validation

// Prediction identities (paper eq. 31-36) and their uncertainties.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <memory>
#include <random>

#include "estimation/predictor.hpp"
#include "model_fixture.hpp"

namespace gaitcast {
namespace {

GaitEstimate make_estimate(const GaitModel& model, double v, double sl, double ds) {
  GaitEstimate e;
  const int n = state_size(model.modes());
  e.t_s = 10.0;
  e.mode = EstimatorMode::Tracking;
  e.x = Eigen::VectorXd::Zero(n);
  e.x(kIdxV) = v;
  e.x(kIdxSl) = sl;
  e.x(kIdxDs) = ds;
  for (int i = 0; i < model.modes(); ++i) e.x(kIdxLatent + i) = 0.3 * (i % 3 - 1);
  Eigen::MatrixXd A = Eigen::MatrixXd::Random(n, n) * 0.01;
  e.P = A * A.transpose() + 1e-5 * Eigen::MatrixXd::Identity(n, n);
  return e;
}

/// Velocity, acceleration and jerk are the time derivatives of the predicted angle (d/dt = v d/ds).
TEST(Predictor, SignalsAreConsistentTimeDerivatives) {
  const GaitModel model = testing::make_random_model(4, 7, 9);
  const Predictor pred(model);
  const GaitEstimate e = make_estimate(model, 0.9, 3.37, 0.49);
  const Vector6 angle_now = Vector6::LinSpaced(-0.2, 0.3);
  const double h = 1e-5;
  HorizonPrediction a, b, c;
  for (double horizon : {0.0, 0.05, 0.4, 1.3}) {
    pred.predict(e, angle_now, horizon, a);
    pred.predict(e, angle_now, horizon + h, b);
    pred.predict(e, angle_now, horizon - h, c);
    for (int ch = 0; ch < kChannels; ++ch) {
      const auto& A = a.channel[static_cast<std::size_t>(ch)];
      const auto& B = b.channel[static_cast<std::size_t>(ch)];
      const auto& C = c.channel[static_cast<std::size_t>(ch)];
      EXPECT_NEAR((B.angle.value - C.angle.value) / (2 * h), A.velocity.value, 1e-5 * (1 + std::abs(A.velocity.value)));
      EXPECT_NEAR((B.velocity.value - C.velocity.value) / (2 * h), A.acceleration.value,
                  1e-4 * (1 + std::abs(A.acceleration.value)));
      EXPECT_NEAR((B.acceleration.value - C.acceleration.value) / (2 * h), A.jerk.value,
                  1e-3 * (1 + std::abs(A.jerk.value)));
    }
  }
  // At horizon 0 the angle is the integration constant (the measured angle now).
  pred.predict(e, angle_now, 0.0, a);
  for (int ch = 0; ch < kChannels; ++ch) EXPECT_NEAR(a.channel[static_cast<std::size_t>(ch)].angle.value, angle_now(ch), 1e-12);
}

/// predict_angles (the dashboard's trajectory, G52) gives exactly predict()'s angles and stds.
TEST(Predictor, AnglesAloneEqualTheFullPrediction) {
  const GaitModel model = testing::make_random_model(4, 7, 9);
  const Predictor pred(model);
  GaitEstimate e = make_estimate(model, 0.9, 3.37, 0.49);
  e.variance_scale = 1.7;
  const Vector6 angle_now = Vector6::LinSpaced(-0.2, 0.3);
  HorizonPrediction full;
  std::array<SignalPrediction, kChannels> angles;
  for (double horizon : {-1.0, -0.35, 0.0, 0.05, 0.4, 1.3}) {
    pred.predict(e, angle_now, horizon, full);
    pred.predict_angles(e, angle_now, horizon, angles);
    for (std::size_t ch = 0; ch < kChannels; ++ch) {
      EXPECT_EQ(angles[ch].value, full.channel[ch].angle.value) << "h " << horizon << " channel " << ch;
      EXPECT_EQ(angles[ch].std, full.channel[ch].angle.std) << "h " << horizon << " channel " << ch;
    }
  }
}

/// The std of a prediction equals the linearized propagation of P: compare with the spread of
/// predictions from states sampled from N(x, P).
TEST(Predictor, StandardDeviationMatchesMonteCarlo) {
  const GaitModel model = testing::make_random_model(3, 6, 4);
  Predictor pred(model);
  GaitEstimate e = make_estimate(model, 0.95, 0.2, 0.5);
  e.P *= 0.01;  // small, so linearization holds
  const Eigen::LLT<Eigen::MatrixXd> llt(e.P);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n01;
  HorizonPrediction mean_pred, p;
  EventPrediction ev_mean, ev;
  pred.predict(e, Vector6::Zero(), 0.3, mean_pred);
  pred.predict_events(e, EventRule::NextCycle, ev_mean);
  const int N = 4000;
  // Velocity and jerk on the channel whose sigma is largest (linearization dominates there too).
  auto widest = [&](auto signal) {
    int best = 0;
    for (int c = 1; c < kChannels; ++c)
      if (signal(mean_pred.channel[static_cast<std::size_t>(c)]).std > signal(mean_pred.channel[static_cast<std::size_t>(best)]).std) best = c;
    return static_cast<std::size_t>(best);
  };
  const std::size_t cv = widest([](const JointPrediction& j) { return j.velocity; });
  const std::size_t cj = widest([](const JointPrediction& j) { return j.jerk; });
  double sum_sq_angle = 0, sum_sq_acc = 0, sum_sq_to = 0, sum_sq_vel = 0, sum_sq_jerk = 0;
  for (int k = 0; k < N; ++k) {
    GaitEstimate s = e;
    Eigen::VectorXd z(e.x.size());
    for (Eigen::Index i = 0; i < z.size(); ++i) z(i) = n01(rng);
    s.x = e.x + llt.matrixL() * z;
    pred.predict(s, Vector6::Zero(), 0.3, p);
    pred.predict_events(s, EventRule::NextCycle, ev);
    sum_sq_angle += std::pow(p.channel[1].angle.value - mean_pred.channel[1].angle.value, 2);
    // Channel 3: its acceleration gradient is far from zero here, so the linearization
    // dominates (where first-order terms nearly cancel, second-order ones take over).
    sum_sq_acc += std::pow(p.channel[3].acceleration.value - mean_pred.channel[3].acceleration.value, 2);
    sum_sq_to += std::pow(ev.legs[0][3].time_to_s - ev_mean.legs[0][3].time_to_s, 2);
    sum_sq_vel += std::pow(p.channel[cv].velocity.value - mean_pred.channel[cv].velocity.value, 2);
    sum_sq_jerk += std::pow(p.channel[cj].jerk.value - mean_pred.channel[cj].jerk.value, 2);
  }
  // Model noise terms are not part of the state spread: compare only the state part.
  const double angle_model = model.sigma2() * 0.95 * 0.3 / model.hyperparameters().points;
  const double to_model = model.event_noise_variance(GaitEvent::TO) / (0.95 * 0.95);
  EXPECT_NEAR(std::sqrt(sum_sq_angle / N), std::sqrt(std::pow(mean_pred.channel[1].angle.std, 2) - angle_model),
              0.05 * mean_pred.channel[1].angle.std);
  EXPECT_NEAR(std::sqrt(sum_sq_acc / N), mean_pred.channel[3].acceleration.std, 0.05 * mean_pred.channel[3].acceleration.std);
  EXPECT_NEAR(std::sqrt(sum_sq_to / N), std::sqrt(std::pow(ev_mean.legs[0][3].std_s, 2) - to_model),
              0.05 * ev_mean.legs[0][3].std_s);
  // Velocity carries the model's own noise v^2 sigma^2 (eq. 28); jerk has none.
  const double vel_model = 0.95 * 0.95 * model.sigma2();
  const double vel_state = std::sqrt(std::pow(mean_pred.channel[cv].velocity.std, 2) - vel_model);
  EXPECT_NEAR(std::sqrt(sum_sq_vel / N), vel_state, 0.05 * vel_state) << "channel " << cv;
  EXPECT_NEAR(std::sqrt(sum_sq_jerk / N), mean_pred.channel[cj].jerk.std, 0.05 * mean_pred.channel[cj].jerk.std)
      << "channel " << cj;
}

/// variance_scale (the subject's NIS level, >= 1) scales every predicted variance; below 1 it
/// never narrows them.
TEST(Predictor, VarianceScaleWidensEverySigmaAndNeverNarrows) {
  const GaitModel model = testing::make_random_model(3, 6, 4);
  const Predictor pred(model);
  GaitEstimate e = make_estimate(model, 0.95, 0.2, 0.5);
  HorizonPrediction base, scaled;
  EventPrediction ev_base, ev_scaled;
  pred.predict(e, Vector6::Zero(), 0.3, base);
  pred.predict_events(e, ev_base);
  for (double scale : {4.0, 0.25}) {
    e.variance_scale = scale;
    pred.predict(e, Vector6::Zero(), 0.3, scaled);
    pred.predict_events(e, ev_scaled);
    const double f = std::sqrt(std::max(1.0, scale));
    for (std::size_t c = 0; c < base.channel.size(); ++c) {
      EXPECT_NEAR(scaled.channel[c].angle.std, f * base.channel[c].angle.std, 1e-12 * f);
      EXPECT_NEAR(scaled.channel[c].velocity.std, f * base.channel[c].velocity.std, 1e-9 * f);
      EXPECT_NEAR(scaled.channel[c].jerk.std, f * base.channel[c].jerk.std, 1e-6 * f * base.channel[c].jerk.std);
      EXPECT_DOUBLE_EQ(scaled.channel[c].velocity.value, base.channel[c].velocity.value);
    }
    EXPECT_NEAR(ev_scaled.legs[0][3].std_s, f * ev_base.legs[0][3].std_s, 1e-12);
  }
}

/// eq. (36) jumps a whole cycle once the model phase passes the event; the grace rule reports
/// the event as just overdue instead.
TEST(Predictor, EventRules) {
  const GaitModel model = testing::make_random_model(0, 5, 2);  // mean-only: s_TO = 0.63
  const Predictor pred(model, PredictorConfig{EventRule::Grace, 0.1});
  EventPrediction ep;
  // Left leg phase 0.60: TO 0.03 cycles ahead under both rules.
  GaitEstimate e = make_estimate(model, 1.0, 7.60, 0.5);
  pred.predict_events(e, EventRule::NextCycle, ep);
  EXPECT_NEAR(ep.legs[0][3].time_to_s, 0.03, 1e-12);
  pred.predict_events(e, EventRule::Grace, ep);
  EXPECT_NEAR(ep.legs[0][3].time_to_s, 0.03, 1e-12);
  // Phase 0.65: just past TO. eq. (36): next cycle (0.98 s); grace: overdue by 0.02 s.
  e.x(kIdxSl) = 7.65;
  pred.predict_events(e, EventRule::NextCycle, ep);
  EXPECT_NEAR(ep.legs[0][3].time_to_s, 0.98, 1e-12);
  pred.predict_events(e, EventRule::Grace, ep);
  EXPECT_NEAR(ep.legs[0][3].time_to_s, -0.02, 1e-12);
  // Beyond the grace (0.80 > 0.63 + 0.1): next cycle under both.
  e.x(kIdxSl) = 7.80;
  pred.predict_events(e, EventRule::Grace, ep);
  EXPECT_NEAR(ep.legs[0][3].time_to_s, 0.83, 1e-12);
  // IC is at phase 0; the right leg's phase is s_l - ds = 7.30.
  pred.predict_events(e, EventRule::NextCycle, ep);
  EXPECT_NEAR(ep.legs[0][0].time_to_s, 0.20, 1e-12);
  EXPECT_NEAR(ep.legs[1][0].time_to_s, 0.70, 1e-12);
  EXPECT_NEAR(ep.legs[1][0].at_s, e.t_s + 0.70, 1e-12);
  // Time scales with 1/v.
  e.x(kIdxV) = 0.5;
  pred.predict_events(e, EventRule::NextCycle, ep);
  EXPECT_NEAR(ep.legs[1][0].time_to_s, 1.40, 1e-12);
}

TEST(Predictor, RejectsBadConfig) {
  const GaitModel model = testing::make_random_model(1, 3);
  EXPECT_THROW(Predictor(model, PredictorConfig{EventRule::Grace, 0.7}), std::invalid_argument);
  EXPECT_EQ(parse_event_rule("next-cycle"), EventRule::NextCycle);
  EXPECT_THROW(parse_event_rule("soon"), std::invalid_argument);
}

/// G9 offsets move the event; G11 fuses the sensed timer by inverse variance, only for the same
/// event, and never widens the interval.
TEST(Predictor, SensedTimingShiftsAndFusesEventTimes) {
  const GaitModel model = testing::make_random_model(3, 6, 4);
  const Predictor pred(model);
  GaitEstimate e = make_estimate(model, 1.0, 3.30, 0.5);
  EventPrediction base, shifted, fused;
  pred.predict_events(e, base);
  const EventTiming& ic = base.legs[0][0];
  e.event_phase_offset[0][0] = 0.02;  // G9: this subject's sensed IC comes 0.02 cycles later
  pred.predict_events(e, shifted);
  EXPECT_NEAR(shifted.legs[0][0].at_s - ic.at_s, 0.02, 1e-9);  // v = 1 Hz
  EXPECT_NEAR(shifted.legs[1][0].at_s, base.legs[1][0].at_s, 1e-12);  // the other leg untouched

  e.event_phase_offset[0][0] = 0.0;
  SensedTiming& st = e.sensed_timing[0];
  st.stride_s = 1.0;
  st.stride_std_s = ic.std_s;  // as uncertain as the model: the midpoint
  st.last_s[0] = ic.at_s - 1.0 + 0.06;  // the timer says 60 ms later
  pred.predict_events(e, fused);
  EXPECT_NEAR(fused.legs[0][0].at_s, ic.at_s + 0.03, 1e-9);
  EXPECT_NEAR(fused.legs[0][0].std_s, ic.std_s / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(fused.legs[0][0].time_to_s, fused.legs[0][0].at_s - e.t_s, 1e-12);
  st.last_s[0] = ic.at_s - 1.0 + 0.4;  // a different event (0.4 cycles off): the model's stands
  pred.predict_events(e, fused);
  EXPECT_NEAR(fused.legs[0][0].at_s, ic.at_s, 1e-12);
  EXPECT_NEAR(fused.legs[0][0].std_s, ic.std_s, 1e-12);
  // A stride without its spread (fuzz_msg_conversions found it from a foreign GaitState): no
  // fusion, never NaN.
  st.last_s[0] = ic.at_s - 1.0 + 0.06;
  st.stride_std_s = SensedTiming::kNoTime;
  pred.predict_events(e, fused);
  EXPECT_NEAR(fused.legs[0][0].at_s, ic.at_s, 1e-12);
  EXPECT_NEAR(fused.legs[0][0].std_s, ic.std_s, 1e-12);
}

/// G16: an event the leg's sensor reports but has not reported since the leg's IC is not past.
TEST(Predictor, AnEventTheSensorHasNotReportedIsNotPast) {
  const GaitModel model = testing::make_random_model(0, 5, 2);  // mean-only: s_TO = 0.63
  const Predictor pred(model, PredictorConfig{EventRule::Grace, 0.1});
  GaitEstimate e = make_estimate(model, 1.0, 7.80, 0.5);  // left phase 0.80: past TO
  EventPrediction base, ep;
  pred.predict_events(e, base);
  ASSERT_NEAR(base.legs[0][3].time_to_s, 0.83, 1e-12);  // the next stride's (EventRules)
  SensedTiming& st = e.sensed_timing[0];
  st.reports = {true, false, true, true};  // an insole without FF
  st.reported_s[0] = e.t_s - 0.80;         // this stride's IC, reported
  pred.predict_events(e, ep);
  EXPECT_NEAR(ep.legs[0][3].time_to_s, 0.0, 1e-12);  // TO not reported yet: due now, not in 0.83 s
  EXPECT_NEAR(ep.legs[0][3].at_s, e.t_s, 1e-12);
  EXPECT_NEAR(ep.legs[1][3].at_s, base.legs[1][3].at_s, 1e-12);  // the other leg untouched
  e.x(kIdxSl) = 7.65;  // grace: overdue by 0.02 s, but not reported: not in the past either
  st.reported_s[0] = e.t_s - 0.65;
  pred.predict_events(e, ep);
  EXPECT_NEAR(ep.legs[0][3].time_to_s, 0.0, 1e-12);
  e.x(kIdxSl) = 7.60;  // ahead anyway: unchanged
  st.reported_s[0] = e.t_s - 0.60;
  pred.predict_events(e, ep);
  EXPECT_NEAR(ep.legs[0][3].time_to_s, 0.03, 1e-12);
  e.x(kIdxSl) = 7.80;
  st.reported_s[0] = e.t_s - 0.80;
  const auto unchanged = [&](const char* why) {
    pred.predict_events(e, ep);
    for (int k = 1; k < kEvents; ++k)
      EXPECT_NEAR(ep.legs[0][static_cast<std::size_t>(k)].at_s, base.legs[0][static_cast<std::size_t>(k)].at_s, 1e-12)
          << why << ", event " << k;
  };
  st.reported_s[3] = e.t_s - 0.17;  // this stride's TO was reported
  unchanged("TO reported");
  st.reported_s[3] = SensedTiming::kNoTime;
  st.reported_s[0] = e.t_s - 1.05;  // the last IC more than a stride ago: it was missed
  unchanged("IC a stride ago");
  st.reported_s[0] = SensedTiming::kNoTime;
  unchanged("no IC yet");
  st.reported_s[0] = e.t_s - 0.80;
  st.reports[0] = false;  // a sensor without IC has no stride to anchor the rule
  unchanged("IC not reported by the sensor");
  // HO was missed but TO came after it: the stance is over, HO is not held at now.
  st.reports = {true, false, true, true};
  st.reported_s[3] = e.t_s - 0.17;
  unchanged("HO missed, TO reported");
}

}  // namespace
}  // namespace gaitcast

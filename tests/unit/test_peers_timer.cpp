// The timer peer (docs/method.md G21, G23) on synthetic walks with known truth.
#include <gtest/gtest.h>

#include "peer_test_util.hpp"
#include "validation/trial_truth.hpp"

namespace gaitcast::validation {
namespace {

using peer_test::only_ic;
using peer_test::sensed_events;
using peer_test::steady_walk;
using peer_test::true_next;

TimerConfig timer_config(std::array<bool, kEvents> sensed) {
  TimerConfig c;
  c.sensed = sensed;
  c.mean_event_phase = {0.0, synth_mean_event_timing(GaitEvent::FF), synth_mean_event_timing(GaitEvent::HO),
                        synth_mean_event_timing(GaitEvent::TO)};
  return c;
}

Vector6 angles(const Trial& t, Eigen::Index i) { return t.angles_rad.row(i).transpose(); }

TEST(NextOccurrence, GraceRuleAtTheEdges) {
  EXPECT_DOUBLE_EQ(next_occurrence_s(0.0, 1.0, 0.5, 0.1), 1.0);   // next stride
  EXPECT_DOUBLE_EQ(next_occurrence_s(0.0, 1.0, 1.05, 0.1), 1.0);  // overdue within the grace
  EXPECT_DOUBLE_EQ(next_occurrence_s(0.0, 1.0, 1.15, 0.1), 2.0);  // past the grace: one more stride
  EXPECT_DOUBLE_EQ(next_occurrence_s(0.0, 1.0, 3.5, 0.1), 4.0);   // several strides missed
  EXPECT_DOUBLE_EQ(next_occurrence_s(0.0, 1.0, -5.0, 0.1), 1.0);  // never before last + one stride
}

// With an IC foot sensor on a steady walk the next IC is last IC + stride: within a few ms.
TEST(TimerPeer, SensedIcPredictsTheNextIcWithinMilliseconds) {
  const SynthTrial st = steady_walk("tsteady", 1.1);
  const Trial& tr = st.trial;
  TimerPeer peer(timer_config(only_ic()));
  auto sensed = sensed_events(tr, only_ic(), 0.02);
  std::size_t next = 0;
  PeerPrediction p;
  int checked = 0, without = 0;
  double worst = 0.0, worst_phase = 0.0;
  for (Eigen::Index i = 0; i < tr.samples(); ++i) {
    const double t = tr.time_s(i);
    for (; next < sensed.size() && sensed[next].arrival_s <= t; ++next) peer.on_sensed_event(sensed[next].event);
    peer.on_sample(t, angles(tr, i));
    if (!peer.predict(t, p)) {
      ++without;
      continue;
    }
    for (Leg leg : kAllLegs) {
      const auto l = static_cast<std::size_t>(leg);
      const double truth = true_next(tr, leg, GaitEvent::IC, t - 0.1 * 1.1);  // grace: just-overdue counts
      if (!std::isfinite(truth)) continue;
      worst = std::max(worst, std::abs(p.next_event_s[l][0] - truth));
      const double s = peer_test::sample_phase(st, leg, t);
      worst_phase = std::max(worst_phase, std::abs(p.phase[l] - s) > 0.5 ? 0.0 : std::abs(p.phase[l] - s));
      ++checked;
    }
  }
  EXPECT_GT(checked, 4000);
  EXPECT_GT(without, 100);  // no prediction before two strides of each leg
  EXPECT_LT(worst, 0.005) << "next IC error, s";
  EXPECT_LT(worst_phase, 0.03) << "phase error within the 20 ms arrival delay, cycles";
}

TEST(TimerPeer, NoPredictionUntilTwoStridesOfEachLeg) {
  TimerPeer peer(timer_config(only_ic()));
  PeerPrediction p;
  Vector6 q = Vector6::Zero();
  peer.on_sample(0.0, q);
  for (double t : {0.1, 1.2, 2.3}) peer.on_sensed_event({t, Leg::Left, GaitEvent::IC});
  for (double t : {0.65, 1.75}) peer.on_sensed_event({t, Leg::Right, GaitEvent::IC});
  EXPECT_FALSE(peer.predict(2.4, p)) << "right leg has one stride";
  peer.on_sensed_event({2.85, Leg::Right, GaitEvent::IC});
  ASSERT_TRUE(peer.predict(2.9, p));
  EXPECT_NEAR(p.next_event_s[0][0], 3.4, 1e-12);
  EXPECT_NEAR(p.phase[0], 0.6 / 1.1, 1e-12);
  // Out of order and unsensed types are refused and counted.
  peer.on_sensed_event({2.0, Leg::Left, GaitEvent::IC});
  peer.on_sensed_event({2.5, Leg::Left, GaitEvent::TO});
  EXPECT_EQ(peer.events_rejected(), 2);
  // The mean of the last three strides only: a fourth, longer stride moves it.
  peer.on_sensed_event({3.4, Leg::Left, GaitEvent::IC});
  peer.on_sensed_event({4.9, Leg::Left, GaitEvent::IC});
  EXPECT_NEAR(peer.mean_stride_s(Leg::Left), (1.1 + 1.1 + 1.5) / 3.0, 1e-12);
}

// Without sensors: hip flexion peak + the offset learned on other walks of the population.
TEST(TimerPeer, KinematicIcFromTheHipPeakWithLearnedOffset) {
  Dataset train;
  for (int k = 0; k < 4; ++k) train.trials.push_back(peer_test::normal_walk("ttrain" + std::to_string(k), 11 + k).trial);
  const GaitModel model = peer_test::small_model(train);
  const PeerSettings ps = train_peers(train, model, {});
  EXPECT_GT(ps.timer_offset_pairs, 50);
  const SynthTrial st = peer_test::normal_walk("ttest", 99);
  const TrialTruth truth(st.trial, FilterConfig{});
  TimerPeer peer(ps.timer);
  std::array<bool, kEvents> has{true, true, true, true};
  const ModelRun run = run_peer(peer, truth, 0, {}, truth.warmup_end_s(1.1), has);
  const std::vector<double> ic = run.main.event_errors_ms(0, GaitEvent::IC);
  ASSERT_GT(ic.size(), 30u);
  EXPECT_LT(peer_test::median_abs(ic), 25.0) << "IC 0.2 s ahead, ms";
  EXPECT_LT(run.main.phase_rmse_pct(), 4.0);
  EXPECT_GT(run.excluded.at("warmup_instants_without_prediction"), 0);
}

// Scored with gaitcast's own code: perfect sensed events on a steady walk give ~0 error.
TEST(TimerPeer, ScoredLikeGaitcastWithSensedEvents) {
  const SynthTrial st = steady_walk("tscore", 1.0, 30.0);
  const TrialTruth truth(st.trial, FilterConfig{});
  std::array<bool, kEvents> ic_to{true, false, false, true};
  TimerPeer peer(timer_config(ic_to));
  const ModelRun run = run_peer(peer, truth, 0, sensed_events(st.trial, ic_to, 0.02), truth.warmup_end_s(1.0),
                                {true, true, true, true});
  for (GaitEvent ev : {GaitEvent::IC, GaitEvent::TO}) {
    const EventSummary s = summarize_event_errors(run.main.event_errors_ms(0, ev));
    EXPECT_GT(s.n, 40);
    EXPECT_LT(std::abs(s.median_ms), 3.0) << to_string(ev);
    EXPECT_LT(s.iqr_ms(), 3.0) << to_string(ev);
  }
  EXPECT_GT(run.excluded.at("events_not_locked") + run.excluded.at("warmup_events_not_locked"), 0);
  EXPECT_GT(run.main.instants, 2000);
}

}  // namespace
}  // namespace gaitcast::validation

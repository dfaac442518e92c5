// The adaptive-oscillator peer (docs/method.md G22) on synthetic walks with known truth.
#include <gtest/gtest.h>

#include "peer_test_util.hpp"
#include "validation/trial_truth.hpp"

namespace gaitcast::validation {
namespace {

constexpr double kTwoPi = 2.0 * kPi;

OscillatorConfig oscillator_config(double omega0) {
  OscillatorConfig c;
  c.omega0_rad_s = omega0;
  c.mean_event_phase = {0.0, synth_mean_event_timing(GaitEvent::FF), synth_mean_event_timing(GaitEvent::HO),
                        synth_mean_event_timing(GaitEvent::TO)};
  return c;
}

// Started 15 % off the true frequency, ω reaches 2π/T within 2 % in 6 strides and stays there.
TEST(AdaptiveOscillator, LocksToTheWalkingFrequency) {
  for (double start : {0.85, 1.15}) {
    const double stride = 1.05;
    const SynthTrial st = peer_test::steady_walk("aolock", stride, 40.0);
    const Trial& tr = st.trial;
    AdaptiveOscillatorPeer peer(oscillator_config(start * kTwoPi / stride));
    double worst_after = 0.0;
    for (Eigen::Index i = 0; i < tr.samples(); ++i) {
      const double t = tr.time_s(i);
      peer.on_sample(t, tr.angles_rad.row(i).transpose());
      if (t > 6 * stride)
        for (Leg leg : kAllLegs) worst_after = std::max(worst_after, std::abs(peer.omega(leg) * stride / kTwoPi - 1.0));
    }
    EXPECT_LT(worst_after, 0.02) << "start at " << start << " x the true frequency";
  }
}

// A pure sine whose zero crossing is not at IC: the offset observed at each sensed IC (30 ms
// late) makes the phase track the true phase (Yan et al. 2017).
TEST(AdaptiveOscillator, SensedIcSetsTheOffset) {
  OscillatorConfig c = oscillator_config(kTwoPi);
  c.sensed_ic = true;
  AdaptiveOscillatorPeer peer(c);
  const double T = 1.0, dt = 0.01;
  std::vector<ArrivingEvent> sensed;
  for (int k = 5; k < 30; ++k)  // IC (true phase 0) at k·T + 0.3 for both legs' phases
    for (Leg leg : kAllLegs) sensed.push_back({{k * T + 0.3, leg, GaitEvent::IC}, k * T + 0.33});
  std::size_t next = 0;
  PeerPrediction p;
  double worst = 0.0;
  int checked = 0;
  for (int i = 0; i <= 3000; ++i) {
    const double t = i * dt;
    for (; next < sensed.size() && sensed[next].arrival_s <= t + 1e-12; ++next) peer.on_sensed_event(sensed[next].event);
    const double s = (t - 0.3) - std::floor(t - 0.3);  // true phase of both legs' ICs
    Vector6 q = Vector6::Zero();
    q(channel(Leg::Left, Joint::Hip)) = 0.3 * std::sin(kTwoPi * (s + 0.2));
    q(channel(Leg::Right, Joint::Hip)) = 0.3 * std::sin(kTwoPi * (s + 0.2));
    peer.on_sample(t, q);
    if (t < 20.0 || !peer.predict(t, p)) continue;
    double e = p.phase[0] - s;
    e -= std::round(e);
    worst = std::max(worst, std::abs(e));
    if (s > 0.05 && s < 0.85) {
      EXPECT_NEAR(p.next_event_s[0][0] - t, (1.0 - s) * T, 0.03) << "t = " << t;
    }
    ++checked;
  }
  EXPECT_GT(checked, 900);
  EXPECT_LT(worst, 0.02) << "phase error, cycles";
  peer.on_sensed_event({1e9, Leg::Left, GaitEvent::IC});  // from the future: refused, counted
  EXPECT_EQ(peer.events_rejected(), 1);
}

// ν, η and the IC offset from training walks only; on a new subject's walk the phase RMSE
// and the IC predictions 0.2 s ahead are those of a working oscillator.
TEST(AdaptiveOscillator, TrainedOnOtherWalksTracksPhaseOnANewOne) {
  Dataset train;
  for (int k = 0; k < 4; ++k) train.trials.push_back(peer_test::normal_walk("atrain" + std::to_string(k), 21 + k).trial);
  const GaitModel model = peer_test::small_model(train);
  const PeerSettings ps = train_peers(train, model, {});
  EXPECT_LT(ps.oscillator_train_phase_rmse_pct, 5.0);
  const SynthTrial st = peer_test::normal_walk("atest", 77);
  const TrialTruth truth(st.trial, FilterConfig{});
  AdaptiveOscillatorPeer peer(ps.oscillator);
  const ModelRun run = run_peer(peer, truth, 0, {}, truth.warmup_end_s(1.1), {true, true, true, true});
  EXPECT_LT(run.main.phase_rmse_pct(), 5.0);
  const EventSummary ic = summarize_event_errors(run.main.event_errors_ms(0, GaitEvent::IC));
  EXPECT_GT(ic.n, 30);
  EXPECT_LT(std::abs(ic.median_ms), 40.0);
  EXPECT_EQ(ic.outliers_over_1s, 0);
}

TEST(AdaptiveOscillator, BadConfigIsRefusedWithTheKey) {
  OscillatorConfig c = oscillator_config(kTwoPi);
  c.nu = -1.0;
  try {
    AdaptiveOscillatorPeer peer(c);
    FAIL() << "accepted nu = -1";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("nu"), std::string::npos);
  }
}

}  // namespace
}  // namespace gaitcast::validation

namespace gaitcast::validation {
namespace {

// Strictly causal through the scoring harness: changing the walk after t0, and the sensed
// events arriving after t0, leaves every instant's predictions up to t0 unchanged.
TEST(Peers, PredictionsDependOnlyOnThePast) {
  const SynthTrial st = peer_test::normal_walk("pcausal", 5, 20.0);
  Trial changed = st.trial;
  const double t0 = 12.0;
  for (Eigen::Index i = 0; i < changed.samples(); ++i)
    if (changed.time_s(i) > t0) changed.angles_rad.row(i) *= 0.5;
  std::array<bool, kEvents> ic_to{true, false, false, true};
  std::vector<ArrivingEvent> sensed = peer_test::sensed_events(st.trial, ic_to, 0.02);
  std::vector<ArrivingEvent> altered = sensed;
  for (ArrivingEvent& e : altered)
    if (e.arrival_s > t0 + 0.1) e.event.t_s -= 0.15, e.arrival_s -= 0.1;  // still arriving after t0
  TimerConfig tc;
  tc.sensed = ic_to;
  tc.mean_event_phase = {0.0, 0.13, 0.42, 0.62};
  OscillatorConfig oc;
  oc.sensed_ic = true;
  oc.mean_event_phase = tc.mean_event_phase;
  const std::array<bool, kEvents> has{true, true, true, true};
  auto snapshots = [&](const Trial& tr, const std::vector<ArrivingEvent>& ev, bool timer) {
    const TrialTruth truth(tr, FilterConfig{});
    std::vector<EventSnapshot> snaps;
    TimerPeer tp(tc);
    AdaptiveOscillatorPeer ap(oc);
    run_peer(timer ? static_cast<PeerBaseline&>(tp) : ap, truth, 0, ev, 1.0, has, 0.018, &snaps);
    std::vector<double> out;
    for (const EventSnapshot& s : snaps)
      if (s.t_s <= t0 - 0.018 && s.locked)
        for (int l = 0; l < kLegs; ++l) out.insert(out.end(), {s.at_s[0][l][0], s.at_s[0][l][3]});
    return out;
  };
  for (bool timer : {true, false}) {
    const std::vector<double> a = snapshots(st.trial, sensed, timer), b = snapshots(changed, altered, timer);
    EXPECT_GT(a.size(), 2000u);
    EXPECT_EQ(a, b) << (timer ? "timer" : "adaptive_oscillator");
  }
}

}  // namespace
}  // namespace gaitcast::validation

// The three real services on loopback, a synthetic walk replayed through the bridge: gait
// states, gait events and horizon replies arrive and equal what the core library computes
// in-process from the same samples with the same model.
#include <gtest/gtest.h>

#include <thread>

#include "model/model_io.hpp"
#include "system_support.hpp"

namespace gaitcast::system_test {
namespace {

struct WalkRun {
  std::vector<msg::GaitState> states;
  std::vector<msg::GaitEvents> events;
  std::vector<msg::HorizonReply> replies;
  std::optional<msg::ServiceStatus> estimator_status;
};

const std::vector<double> kHorizons{0.05, 0.1, 0.5};

bridge::BridgeConfig bridge_config(double rate_hz, double duration_s) {
  bridge::BridgeConfig c;
  c.rate_hz = rate_hz;
  c.duration_s = duration_s;
  c.synthetic_subjects = 1;
  return c;
}

WalkRun run_walk(int domain, double bridge_rate, const std::string& tag) {
  WalkRun run;
  Launcher launch(domain, tag);
  Observer observer(domain);
  auto prediction = launch.prediction();
  auto estimator = launch.estimator();
  // Ready when their writers are discovered (a service that died never gets there).
  if (!observer.wait_for_state_writer(10s) || !observer.wait_for_events_writer(10s) ||
      !observer.wait_for_prediction_service(10s)) {
    ADD_FAILURE() << "a service did not start:\n" << prediction->log() << estimator->log();
    return run;
  }
  // Whether the prediction service has matched the estimator's writer is not visible from
  // outside, and events from states it missed break the comparison (tried without: 2 of 5
  // runs failed), so this one pause stays.
  std::this_thread::sleep_for(500ms);  // estimator <-> prediction discovery
  auto bridge = launch.bridge({"--rate", std::to_string(bridge_rate), "--duration", "6", "--set",
                               "bridge.wait_for_readers=1", "--set", "bridge.wait_timeout_s=10"});
  // Ask for horizons during the walk; the first ones come before the lock.
  while (bridge->running()) {
    if (auto reply = observer.ask("synth01", kHorizons)) run.replies.push_back(*reply);
    std::this_thread::sleep_for(150ms);
  }
  EXPECT_EQ(bridge->wait(5s), std::optional<int>(0)) << bridge->log();
  // The last samples' states and events still in flight: the estimator keeps publishing
  // bridging states after the walk, so there is no last message to wait for.
  std::this_thread::sleep_for(300ms);
  run.states = observer.states("synth01");
  run.events = observer.events("synth01");
  run.estimator_status = observer.status("estimator");
  prediction->signal(SIGTERM);
  estimator->signal(SIGTERM);
  EXPECT_EQ(estimator->wait(10s), std::optional<int>(0)) << estimator->log();
  EXPECT_EQ(prediction->wait(10s), std::optional<int>(0)) << prediction->log();
  return run;
}

void expect_equal_to_reference(const WalkRun& run, double bridge_rate) {
  ASSERT_GT(run.states.size(), 300u);
  EstimatorConfig mhe;
  mhe.sample_time_s = 1.0 / 100.0;
  const Reference ref = compute_reference(bridge_config(bridge_rate, 6), 0, mhe, run.states);
  ASSERT_FALSE(ref.estimates.empty());

  // Gait states: the estimate the core computes from the same samples, bit for bit.
  int locked = 0, compared = 0;
  for (const auto& s : run.states) {
    if (s.bridging_gap()) continue;
    const GaitEstimate& e = ref.estimates.at(s.seq());
    ASSERT_TRUE(close(s.v_hz(), e.v())) << "state " << s.seq();
    ASSERT_TRUE(close(s.s_l(), e.s_l())) << "state " << s.seq();
    ASSERT_TRUE(close(s.phase_offset(), e.x(kIdxDs))) << "state " << s.seq();
    ASSERT_EQ(s.x_star().size(), static_cast<std::size_t>(e.x.size() - kIdxLatent));
    for (std::size_t i = 0; i < s.x_star().size(); ++i) ASSERT_TRUE(close(s.x_star()[i], e.x(kIdxLatent + static_cast<int>(i))));
    const int n = static_cast<int>(e.x.size());
    ASSERT_EQ(s.covariance().size(), static_cast<std::size_t>(n * (n + 1) / 2));
    std::size_t k = 0;
    for (int r = 0; r < n; ++r)
      for (int c = r; c < n; ++c) ASSERT_TRUE(close(s.covariance()[k++], e.P(r, c))) << "P(" << r << "," << c << ")";
    ASSERT_EQ(s.locked(), e.locked());
    locked += s.locked() ? 1 : 0;
    ++compared;
  }
  EXPECT_GT(locked, compared / 2) << "the estimator should lock within the first second";

  // Gait events: Predictor::predict_events on the reference estimate.
  const GaitModel model = load_model(model_path());
  Predictor predictor(model);  // keeps a reference: the model must outlive it
  int events_compared = 0;
  for (const auto& ev : run.events) {
    if (ev.bridging_gap()) continue;  // predicted through the end of the walk: no reference
    auto it = ref.estimates.find(ev.state_seq());
    ASSERT_NE(it, ref.estimates.end());
    if (!ev.locked()) continue;
    EventPrediction expected;
    predictor.predict_events(it->second, expected);
    for (int leg = 0; leg < kLegs; ++leg)
      for (int e = 0; e < kEvents; ++e) {
        const auto& want = expected.legs[static_cast<std::size_t>(leg)][static_cast<std::size_t>(e)];
        const auto& got = ev.legs()[static_cast<std::size_t>(leg)].events()[static_cast<std::size_t>(e)];
        ASSERT_EQ(got.available(), want.available);
        ASSERT_TRUE(close(got.time_to_next_s(), want.time_to_s)) << "state " << ev.state_seq() << " leg " << leg << " event " << e;
        ASSERT_TRUE(close(got.time_to_next_std_s(), want.std_s));
        ASSERT_EQ(got.predicted_stamp_ns(), ev.stamp_ns() + std::llround(want.time_to_s * 1e9));
      }
    ++events_compared;
  }
  EXPECT_GT(events_compared, 200);

  // Horizon replies: Predictor::predict from the reference estimate and the sample's angle.
  int ok = 0;
  for (const auto& r : run.replies) {
    if (r.bridging_gap()) continue;
    if (r.status() != msg::REPLY_OK) {
      EXPECT_TRUE(r.status() == msg::REPLY_NO_ESTIMATE_YET || r.status() == msg::REPLY_UNKNOWN_SUBJECT) << r.status();
      continue;
    }
    ++ok;
    const GaitEstimate& e = ref.estimates.at(r.state_seq());
    ASSERT_EQ(r.predictions().size(), kHorizons.size());
    for (std::size_t h = 0; h < kHorizons.size(); ++h) {
      HorizonPrediction want;
      predictor.predict(e, ref.angles.at(r.state_seq()), kHorizons[h], want);
      const auto& got = r.predictions()[h];
      for (int c = 0; c < kChannels; ++c) {
        const auto i = static_cast<std::size_t>(c);
        const JointPrediction& w = want.channel[i];
        ASSERT_TRUE(close(got.angle_rad()[i], w.angle.value)) << "h " << kHorizons[h] << " ch " << c;
        ASSERT_TRUE(close(got.angle_std_rad()[i], w.angle.std));
        ASSERT_TRUE(close(got.velocity_rad_s()[i], w.velocity.value));
        ASSERT_TRUE(close(got.velocity_std_rad_s()[i], w.velocity.std));
        ASSERT_TRUE(close(got.acceleration_rad_s2()[i], w.acceleration.value));
        ASSERT_TRUE(close(got.acceleration_std_rad_s2()[i], w.acceleration.std));
        ASSERT_TRUE(close(got.jerk_rad_s3()[i], w.jerk.value));
        ASSERT_TRUE(close(got.jerk_std_rad_s3()[i], w.jerk.std));
      }
    }
  }
  EXPECT_GT(ok, 10) << "horizon replies with status ok";
}

TEST(EndToEnd, EventsAndHorizonsEqualTheCoreLibraryAt100Hz) {
  const WalkRun run = run_walk(180, 100, "e2e100");
  expect_equal_to_reference(run, 100);
  ASSERT_TRUE(run.estimator_status);
  EXPECT_EQ(run.estimator_status->rejected(), 0u);
  EXPECT_EQ(run.estimator_status->decimated(), 0u);
}

TEST(EndToEnd, A500HzBridgeIsDecimatedTo100HzAndStillEqualsTheCoreLibrary) {
  const WalkRun run = run_walk(181, 500, "e2e500");
  expect_equal_to_reference(run, 500);
  // Every 5th JointState is used.
  int steps_of_five = 0, steps = 0;
  for (std::size_t i = 1; i < run.states.size(); ++i) {
    if (run.states[i].bridging_gap() || run.states[i - 1].bridging_gap()) continue;
    ++steps;
    steps_of_five += run.states[i].joint_seq() - run.states[i - 1].joint_seq() == 5 ? 1 : 0;
  }
  EXPECT_GT(steps_of_five, steps * 9 / 10);
  ASSERT_TRUE(run.estimator_status);
  EXPECT_GT(run.estimator_status->decimated(), 3 * run.states.size());
}

}  // namespace
}  // namespace gaitcast::system_test

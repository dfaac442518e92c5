// Sensor faults end to end (issue 7, item 1; docs/reliability.md "Sensor faults"): the real
// estimator service is fed a synthetic walk with known truth by the JointInjector, a fault is
// injected, and after it the walk continues clean. For every fault:
// - the estimator stays up (TearDown: still running, clean exit on SIGTERM);
// - refused samples are counted under their reason in ServiceStatus.rejected_by_reason;
// - every published GaitState is finite and inside the estimator's bounds;
// - the GaitState flags (conforming, nis, diverged, reinitialized, after_gap, bridging_gap,
//   locked) show the fault;
// - the estimator re-locks (locked, |phase error| < 3 % of a cycle on both legs, |v error| <
//   3 %, for half a stride) within two strides after the fault ends; the time is printed
//   ("FAULT ...") and recorded in docs/reliability.md.
// Single bad samples of each class (NaN, Inf, duplicates, out of order, time backwards, a
// 0.2 s gap, foreign types) are in test_bad_samples.cpp; here are the faults that last.
// Domains 210-217 (see system_support.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "sensor_faults_fixture.hpp"

namespace gaitcast::system_test {
namespace {

TEST_F(SensorFaults, AFrozenJointIsMaskedCountedAndTrackingContinues) {
  start(210);
  injector_->publish_good(300);
  const std::uint64_t fault_seq = injector_->last().seq() + 1;
  const int knee = 1;  // knee_l
  double held = 0;
  bool first = true;
  publish_faulty(200, [&](msg::JointState& s) {  // 2 s: the encoder repeats one reading
    if (first) held = s.angle_rad()[knee];
    first = false;
    s.angle_rad()[knee] = held;
    s.velocity_rad_s()[knee] = 0.0;
    return true;
  });
  const std::uint64_t good_seq = injector_->last().seq() + 1;
  injector_->publish_good(300);
  ASSERT_TRUE(wait_until([&] { return states_after_seq(good_seq + 250) > 0; }, 5s));
  expect_finite_and_bounded();
  expect_tracking_before(fault_seq);
  // Counted once, and every state from estimator.frozen_after_s (0.15 s) on says the knee is
  // not used (nis_dof 5, angle_valid false) until it moves again.
  ASSERT_TRUE(wait_until([&] { return observer_->reason_count("estimator", "frozen_channel") >= 1; }, 3s));
  EXPECT_EQ(observer_->reason_count("estimator", "frozen_channel"), 1u);
  int masked = 0, during = 0, ok_during = 0;
  for (const auto& s : observer_->states("synth01")) {
    if (s.bridging_gap() || s.joint_seq() < fault_seq + 20 || s.joint_seq() >= good_seq) continue;
    ++during;
    masked += s.nis_dof() == 5 && !s.angle_valid()[knee] ? 1 : 0;
    const auto truth = injector_->truth_at(s.stamp_ns());
    const double pe = std::max(std::abs(wrap(s.s_l() - truth.s_l)), std::abs(wrap(s.s_r() - truth.s_r)));
    ok_during += s.locked() && pe < kPhaseTol && std::abs(s.v_hz() / truth.v_hz - 1.0) < kSpeedTol ? 1 : 0;
  }
  ASSERT_GT(during, 150);
  EXPECT_EQ(masked, during) << "the frozen knee is masked in every state after detection";
  const double within = static_cast<double>(ok_during) / during;
  std::printf("frozen: %d of %d states during the fault masked, %.0f %% within tolerance\n", masked, during,
              100.0 * within);
  EXPECT_GT(within, 0.9) << "tracking continues on the other five channels";
  const Flags f = flags_between(fault_seq, good_seq + 220);
  report("frozen_joint", recovery_after(good_seq), f);
}

TEST_F(SensorFaults, VelocitySpikesAreFlaggedWithoutLosingTheLock) {
  start(211);
  injector_->publish_good(300);
  const std::uint64_t fault_seq = injector_->last().seq() + 1;
  int n = 0;
  publish_faulty(150, [&](msg::JointState& s) {  // a 30 rad/s glitch every 0.3 s
    if (n++ % 30 == 0) s.velocity_rad_s()[5] += 30.0;
    return true;
  });
  const std::uint64_t good_seq = injector_->last().seq() + 1;
  injector_->publish_good(250);
  ASSERT_TRUE(wait_until([&] { return states_after_seq(good_seq + 200) > 0; }, 5s));
  expect_finite_and_bounded();
  expect_tracking_before(fault_seq);
  const Flags f = flags_between(fault_seq, good_seq);
  EXPECT_GT(f.max_nis, 100.0) << "a spike's innovation is far outside the model";
  EXPECT_EQ(observer_->status("estimator")->rejected(), 0u) << "finite spikes are not refused, they are flagged";
  report("spikes", recovery_after(good_seq), f);
}

TEST_F(SensorFaults, DelayedSamplesAreBridgedThenUsed) {
  start(212);
  injector_->publish_good(300);
  const std::uint64_t fault_seq = injector_->last().seq() + 1;
  std::vector<msg::JointState> held;
  publish_faulty(30, [&](msg::JointState& s) {  // 300 ms late, then all at once, in order
    held.push_back(s);
    return false;
  });
  for (const auto& s : held) injector_->publish(s);
  const std::uint64_t good_seq = injector_->last().seq() + 1;
  injector_->publish_good(250);
  ASSERT_TRUE(wait_until([&] { return states_after_seq(good_seq + 200) > 0; }, 5s));
  expect_finite_and_bounded();
  expect_tracking_before(fault_seq);
  ASSERT_TRUE(observer_->wait_status("estimator", "main", [](const auto& s) { return s.published() > 500; }, 3s));
  auto st = observer_->status("estimator");
  // The 30 late samples arrive in a burst. A subject's inbox holds estimator.inbox_depth (16)
  // samples and drops the oldest when full (fresher data wins; counted as dropped), so part of
  // the burst is skipped; it shows as a gap with its count (measured: 15 of 30 used).
  EXPECT_LT(st->missing(), 30u) << "late but in order: used, as far as the sensor stream delivered them";
  EXPECT_EQ(st->rejected(), 0u) << "late but in order: not refused";
  int used_late = 0, stamp_regressions = 0;
  std::int64_t last_stamp = INT64_MIN;
  for (const auto& s : observer_->states("synth01")) {
    used_late += !s.bridging_gap() && s.joint_seq() >= fault_seq && s.joint_seq() < good_seq ? 1 : 0;
    if (s.stamp_ns() < last_stamp) ++stamp_regressions;
    last_stamp = std::max(last_stamp, s.stamp_ns());
  }
  std::printf("delayed: %d of 30 late samples estimated, gaps %llu, missing %llu, dropped %llu; %d states with a stamp "
              "older than an earlier state's (late measured states after predicted ones)\n",
              used_late, static_cast<unsigned long long>(st->gaps()), static_cast<unsigned long long>(st->missing()),
              static_cast<unsigned long long>(st->dropped()), stamp_regressions);
  EXPECT_GT(used_late, 0);
  const Flags f = flags_between(fault_seq - 1, good_seq);
  EXPECT_GT(f.bridging, 0) << "while nothing arrives the last estimate is predicted forward, flagged";
  report("delayed_300ms", recovery_after(good_seq), f);
}

TEST_F(SensorFaults, AOneSecondDropoutIsCountedAndRelocks) {
  start(213);
  injector_->publish_good(300);
  const std::uint64_t fault_seq = injector_->last().seq() + 1;
  publish_faulty(100, [](msg::JointState&) { return false; });
  const std::uint64_t good_seq = injector_->last().seq() + 1;
  injector_->publish_good(300);
  ASSERT_TRUE(wait_until([&] { return states_after_seq(good_seq + 250) > 0; }, 5s));
  expect_finite_and_bounded();
  expect_tracking_before(fault_seq);
  ASSERT_TRUE(observer_->wait_status("estimator", "main", [](const auto& s) { return s.gaps() >= 1; }, 3s));
  EXPECT_EQ(observer_->status("estimator")->missing(), 100u);
  const Flags f = flags_between(fault_seq - 1, good_seq + 100);
  EXPECT_GT(f.after_gap, 0);
  EXPECT_GT(f.reinitialized, 0) << "1 s is above gap_reset_s (0.75 s)";
  report("dropout_1s", recovery_after(good_seq), f);
}

TEST_F(SensorFaults, ASuddenSpeedChangeIsFollowed) {
  // 1.25x walking speed within 0.3 s: v +12 %, the fastest that stays inside the speeds the
  // system model was trained on (synthetic subjects at their preferred speed +-5 %).
  SynthConfig w = default_walk();
  w.speed_step_at_s = 4.0;  // walk time; the injector starts at 0
  w.speed_step_ratio = 1.25;
  w.speed_step_ramp_s = 0.3;
  start(214, w);
  injector_->publish_good(400);  // the change happens at 4.0-4.3 s walk time
  const std::uint64_t good_seq = 431;  // seq = tick + 1; first sample after the ramp
  injector_->publish_good(300);
  ASSERT_TRUE(wait_until([&] { return states_after_seq(good_seq + 250) > 0; }, 5s));
  expect_finite_and_bounded();
  expect_tracking_before(400);
  const Flags f = flags_between(400, good_seq + 200);
  // Against the same walk's statistic just before the change (8-10 with the system model here,
  // so a fixed threshold near 1 would pass without any change).
  const Flags before = flags_between(330, 400);
  EXPECT_GT(f.max_nis_window, 1.5 * before.max_nis_window) << "the change shows in the conformance statistic";
  report("speed_x1.25", recovery_after(good_seq), f);
}

// 1.5x (v +22 %) leaves the model's training range. Measured: the estimate stays locked and
// bounded, the windowed NIS per dof stays at ~15-30 (the model does not fit this gait: the
// conformance statistic says so), and v wobbles 1-10 % around the truth within each stride,
// so the 3 % criterion is not met for half a stride in a row (docs/reliability.md). Checked
// here: locked, finite and bounded, the mismatch flagged by the NIS, median |v error| < 5 %.
TEST_F(SensorFaults, ASpeedChangeBeyondTheModelsRangeIsFlaggedByTheConformanceStatistic) {
  SynthConfig w = default_walk();
  w.speed_step_at_s = 4.0;
  w.speed_step_ratio = 1.5;
  w.speed_step_ramp_s = 0.3;
  start(217, w);
  injector_->publish_good(700);
  ASSERT_TRUE(wait_until([&] { return states_after_seq(650) > 0; }, 5s));
  expect_finite_and_bounded();
  std::vector<double> v_err, nisw;
  int unlocked = 0;
  for (const auto& s : observer_->states("synth01")) {
    if (s.bridging_gap() || s.joint_seq() < 531) continue;  // from 1 s after the ramp
    const auto truth = injector_->truth_at(s.stamp_ns());
    v_err.push_back(std::abs(s.v_hz() / truth.v_hz - 1.0));
    nisw.push_back(s.nis_window_per_dof());
    unlocked += s.locked() ? 0 : 1;
  }
  ASSERT_GT(v_err.size(), 100u);
  std::sort(v_err.begin(), v_err.end());
  std::sort(nisw.begin(), nisw.end());
  const double v_med = v_err[v_err.size() / 2], v_p90 = v_err[v_err.size() * 9 / 10], nis_med = nisw[nisw.size() / 2];
  const Recovery r = recovery_after(431);
  std::printf("FAULT speed_x1.5 (beyond the model): recovery %.2f s = %.2f strides; from 1 s after the change: "
              "|v error| median %.3f, p90 %.3f; NIS/dof median %.1f; unlocked %d\n",
              r.seconds, r.strides, v_med, v_p90, nis_med, unlocked);
  RecordProperty("v_err_median", std::to_string(v_med));
  RecordProperty("recovery_strides", std::to_string(r.strides));
  EXPECT_EQ(unlocked, 0);
  EXPECT_GT(nis_med, 5.0) << "the model mismatch must show in the conformance statistic";
  EXPECT_LT(v_med, 0.05);
}

// The same 1.5x change with a model trained on the same 8 subjects walking at 0.8, 1, 1.25 and
// 1.5 times their preferred speed (GAITCAST_SYSTEM_MODEL_SPEEDS, as the paper's model covers
// several treadmill speeds): the new speed is inside the model, and the estimate re-locks
// within two strides like every other fault.
TEST_F(SensorFaults, ASpeedChangeWithinAModelTrainedOnSeveralSpeedsRelocks) {
  SynthConfig w = default_walk();
  w.speed_step_at_s = 4.0;
  w.speed_step_ratio = 1.5;
  w.speed_step_ramp_s = 0.3;
  start(218, w, {"--set", std::string("estimator.model=") + GAITCAST_SYSTEM_MODEL_SPEEDS});
  injector_->publish_good(400);
  const std::uint64_t good_seq = 431;  // first sample after the ramp
  injector_->publish_good(300);
  ASSERT_TRUE(wait_until([&] { return states_after_seq(good_seq + 250) > 0; }, 5s));
  expect_finite_and_bounded();
  expect_tracking_before(400);
  const Flags f = flags_between(400, good_seq + 200);
  // Against the same walk's statistic just before the change (8-10 with the system model here,
  // so a fixed threshold near 1 would pass without any change).
  const Flags before = flags_between(330, 400);
  EXPECT_GT(f.max_nis_window, 1.5 * before.max_nis_window) << "the change shows in the conformance statistic";
  report("speed_x1.5_multispeed_model", recovery_after(good_seq), f);
}

TEST_F(SensorFaults, AStopAndRestartOfWalkingIsDetectedAndRelocks) {
  SynthConfig w = default_walk();
  w.stop_at_s = 3.5;
  w.stop_duration_s = 2.0;
  w.stop_ramp_s = 0.5;
  start(215, w);
  injector_->publish_good(650);  // stop 3.5-4.0 decelerate, 4.0-6.0 stand, 6.0-6.5 restart
  const std::uint64_t good_seq = 651;
  injector_->publish_good(300);
  ASSERT_TRUE(wait_until([&] { return states_after_seq(good_seq + 250) > 0; }, 5s));
  expect_finite_and_bounded();
  expect_tracking_before(350);
  const Flags f = flags_between(400, 600);  // standing still
  EXPECT_GT(f.unlocked, 0) << "standing still must not be reported as tracked walking";
  report("stop_restart", recovery_after(good_seq), f);
}

TEST_F(SensorFaults, SwappedLegsAreFlaggedAndTrackingRecoversWhenFixed) {
  start(216);
  injector_->publish_good(300);
  const std::uint64_t fault_seq = injector_->last().seq() + 1;
  publish_faulty(300, [](msg::JointState& s) {  // 3 s with left and right exchanged
    for (int c = 0; c < 3; ++c) {
      std::swap(s.angle_rad()[c], s.angle_rad()[c + 3]);
      std::swap(s.velocity_rad_s()[c], s.velocity_rad_s()[c + 3]);
      std::swap(s.angle_valid()[c], s.angle_valid()[c + 3]);
      std::swap(s.velocity_valid()[c], s.velocity_valid()[c + 3]);
    }
    return true;
  });
  const std::uint64_t good_seq = injector_->last().seq() + 1;
  injector_->publish_good(300);
  ASSERT_TRUE(wait_until([&] { return states_after_seq(good_seq + 250) > 0; }, 5s));
  expect_finite_and_bounded();
  expect_tracking_before(fault_seq);
  const Flags f = flags_between(fault_seq, fault_seq + 150);
  EXPECT_GT(f.nonconforming + f.diverged, 0) << "a swap is a phase jump of half a cycle: flagged";
  report("legs_swapped", recovery_after(good_seq), f);
  // The swap and its undoing are each a half-cycle jump (ServiceStatus detail).
  expect_half_cycle_jumps_ = true;
  ASSERT_TRUE(observer_->wait_status("estimator", "main", [](const auto&) { return true; }, 3s));
  EXPECT_TRUE(wait_until([&] { return half_cycle_jumps() >= 2; }, 3s)) << observer_->status("estimator")->detail();
  std::printf("legs swapped: %llu half-cycle phase jumps reported\n", static_cast<unsigned long long>(half_cycle_jumps()));
}

}  // namespace
}  // namespace gaitcast::system_test

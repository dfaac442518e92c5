// gaitcast demo-summary's computations on a small synthetic demo log whose answers are known
// by construction: a 100 Hz trial of sines replayed at 100 Hz without filter delay (so every
// stamp falls on a sample), event forecasts off by chosen errors, knee forecasts off by 0.01 rad.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "demo_summary.hpp"

namespace gaitcast::demo {
namespace {

constexpr double kTwoPi = 6.283185307179586;
constexpr std::int64_t kStamp0 = 1'700'000'000'000'000'000;  // beyond a double's exact integers
constexpr int kTicks = 300;
constexpr double kIc[] = {0.603, 1.203, 1.803, 2.403};  // right IC, errors 10, 20, 30, 40 ms
constexpr double kTo[] = {0.953, 1.553};                // left TO, errors -50, -10 ms

double truth(double t, int c) { return 0.3 * std::sin(kTwoPi * t + c); }

Trial sine_trial() {
  Trial t;
  t.path = "sines.csv";
  t.rate_hz = 100.0;
  t.time_s.resize(kTicks);
  t.angles_rad.resize(kTicks, kChannels);
  for (int k = 0; k < kTicks; ++k) {
    t.time_s(k) = 0.01 * k;
    for (int c = 0; c < kChannels; ++c) t.angles_rad(k, c) = truth(0.01 * k, c);
  }
  for (int i = 0; i < 4; ++i) t.events.push_back({kIc[i], Leg::Right, GaitEvent::IC});
  for (int i = 0; i < 2; ++i) t.events.push_back({kTo[i], Leg::Left, GaitEvent::TO});
  std::sort(t.events.begin(), t.events.end(), [](const EventMark& a, const EventMark& b) { return a.time_s < b.time_s; });
  return t;
}

std::string stamp(int k) { return std::to_string(kStamp0 + static_cast<std::int64_t>(k) * 10'000'000); }
/// The receiver's CLOCK_MONOTONIC at tick k, plus `plus_ns`.
std::string mono(int k, std::int64_t plus_ns = 0) { return std::to_string(1'000'000'000 + std::int64_t{k} * 10'000'000 + plus_ns); }

/// Time to the next of `events` after t, plus that event's error; empty after the last.
std::string time_to_next(const double* events, const double* errors, int n, double t) {
  for (int i = 0; i < n; ++i) {
    if (events[i] > t) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.6f", events[i] - t + errors[i]);
      return buf;
    }
  }
  return "";
}

struct Logs {
  std::string joints, states, events, replies;
};

Logs synthetic_logs() {
  static const double ic_err[] = {0.010, 0.020, 0.030, 0.040}, to_err[] = {-0.050, -0.010};
  Logs l;
  l.joints = "recv_mono_ns,seq,stamp_ns,publish_mono_ns,source_delay_ns,angle0,angle1,angle2,angle3,angle4,angle5\n";
  l.states = "locked,joint_seq,stamp_ns,compute_ns,angle0,angle1,angle2,angle3,angle4,angle5,sensed_events_used\n";
  l.events = "recv_mono_ns,stamp_ns,joint_publish_mono_ns,locked";
  for (const char* leg : {"L", "R"})
    for (const char* ev : {"IC", "FF", "HO", "TO"}) l.events += std::string(",") + leg + "_" + ev + "_t," + leg + "_" + ev + "_std";
  l.events += "\n";
  l.replies = "request_mono_ns,recv_mono_ns,request_id,status,horizon_s,state_stamp_ns,target_stamp_ns,"
              "angle0,angle1,angle2,angle3,angle4,angle5\n";
  char buf[64];
  for (int k = 0; k < kTicks; ++k) {
    const double t = 0.01 * k;
    std::string angles;
    for (int c = 0; c < kChannels; ++c) {
      std::snprintf(buf, sizeof buf, ",%.9f", truth(t, c));
      angles += buf;
    }
    const std::string m = mono(k);
    l.joints += m + "," + std::to_string(k + 1) + "," + stamp(k) + "," + m + ",0" + angles + "\n";
    // compute_ns 1000, 2000, ... 100000 on the first 100 steps (locked), 0 after (not locked).
    l.states += std::string(k < 100 ? "1" : "0") + "," + std::to_string(k + 1) + "," + stamp(k) + "," +
                std::to_string(k < 100 ? 1000 * (k + 1) : 0) + angles + "," + std::to_string(k / 10) + "\n";
    // received 2 ms after the JointState was written, 3 ms after its stamp
    l.events += mono(k, 2'000'000) + "," + stamp(k) + "," + m + ",1";
    for (int leg = 0; leg < 2; ++leg) {
      for (int ev = 0; ev < 4; ++ev) {
        std::string cell;
        if (leg == 1 && ev == 0) cell = time_to_next(kIc, ic_err, 4, t);
        if (leg == 0 && ev == 3) cell = time_to_next(kTo, to_err, 2, t);
        l.events += "," + cell + "," + (cell.empty() ? "" : "0.01");
      }
    }
    l.events += "\n";
    // One 0.1 s horizon request every 10 ticks: knees 0.01 rad off, the other joints exact.
    if (k % 10 == 0 && k + 10 < kTicks) {
      std::string predicted;
      for (int c = 0; c < kChannels; ++c) {
        std::snprintf(buf, sizeof buf, ",%.9f", truth(t + 0.1, c) + (c == 1 || c == 4 ? 0.01 : 0.0));
        predicted += buf;
      }
      l.replies += m + "," + mono(k, 1'500'000) + ",q" + std::to_string(k) +
                   ",0,0.100000," + stamp(k) + "," + stamp(k + 10) + predicted + "\n";
    }
  }
  return l;
}

DemoLogs parse(const Logs& l) {
  DemoLogs d;
  d.joints = CsvTable::parse(l.joints, "joints.csv");
  d.states = CsvTable::parse(l.states, "states.csv");
  d.events = CsvTable::parse(l.events, "events.csv");
  d.replies = CsvTable::parse(l.replies, "replies.csv");
  return d;
}

SummaryOptions options() {
  SummaryOptions o;
  o.rate_hz = 100.0;
  return o;
}

TEST(DemoSummary, AlignsStampsWithTheTrial) {
  const TrialResampler trial(sine_trial(), false);
  const DemoSummary s = summarize(trial, parse(synthetic_logs()), options());
  EXPECT_TRUE(s.alignment.from_joints);
  EXPECT_LT(s.alignment.rms_deg, 1e-6);  // the angles were printed with 9 decimals
  EXPECT_EQ(s.joint_seq_span, kTicks);
  EXPECT_EQ(s.joint_seq_missing, 0);
  ASSERT_TRUE(s.first_lock_s);
  EXPECT_NEAR(*s.first_lock_s, 0.0, 1e-12);
  EXPECT_FALSE(summary_problem(s));
}

TEST(DemoSummary, EventErrorsAreTheForecastsMinusTheTruth) {
  const TrialResampler trial(sine_trial(), false);
  const DemoSummary s = summarize(trial, parse(synthetic_logs()), options());
  ASSERT_EQ(s.events.size(), 2u);
  const EventErrors& ic = s.events.at(GaitEvent::IC);
  EXPECT_EQ(ic.n, 4u);
  // Type-7 quantiles of 10, 20, 30, 40 ms.
  EXPECT_NEAR(ic.median_ms, 25.0, 1e-3);
  EXPECT_NEAR(ic.iqr_ms, 15.0, 1e-3);
  EXPECT_NEAR(ic.p05_ms, 11.5, 1e-3);
  EXPECT_NEAR(ic.p95_ms, 38.5, 1e-3);
  const EventErrors& to = s.events.at(GaitEvent::TO);
  EXPECT_EQ(to.n, 2u);
  EXPECT_NEAR(to.median_ms, -30.0, 1e-3);
  EXPECT_EQ(to.beyond_1s, 0u);
  EXPECT_EQ(s.events.count(GaitEvent::FF), 0u);
}

TEST(DemoSummary, HorizonErrorsAgainstTheTrialAndTheHoldBaseline) {
  const TrialResampler trial(sine_trial(), false);
  const DemoSummary s = summarize(trial, parse(synthetic_logs()), options());
  ASSERT_EQ(s.horizons.size(), 1u);
  const HorizonErrors& h = s.horizons.begin()->second;
  EXPECT_DOUBLE_EQ(s.horizons.begin()->first, 0.1);
  EXPECT_EQ(h.n, 29u);
  const double knee_deg = 0.01 * kRadToDeg;
  EXPECT_NEAR(h.knee_rmse_deg, knee_deg, 1e-5);
  ASSERT_TRUE(h.knee_median_abs_deg);
  EXPECT_NEAR(*h.knee_median_abs_deg, knee_deg, 1e-5);
  EXPECT_NEAR(h.all_joints_rmse_deg, knee_deg * std::sqrt(2.0 / 6.0), 1e-5);
  EXPECT_NEAR(h.per_joint_rmse_deg[0], 0.0, 1e-5);
  // Holding: sin(x) - sin(x + 0.2 pi) over whole periods has RMS 2 sin(0.1 pi) / sqrt(2).
  double hold = 0.0;
  for (int k = 0; k + 10 < kTicks; k += 10) {
    for (int c : {1, 4}) hold += std::pow((truth(0.01 * k, c) - truth(0.01 * k + 0.1, c)) * kRadToDeg, 2);
  }
  EXPECT_NEAR(h.knee_hold_rmse_deg, std::sqrt(hold / 58.0), 1e-5);
}

TEST(DemoSummary, ComputeTimeAndLatency) {
  const TrialResampler trial(sine_trial(), false);
  const DemoSummary s = summarize(trial, parse(synthetic_logs()), options());
  ASSERT_TRUE(s.compute_tracking_us);
  EXPECT_EQ(s.compute_tracking_us->n, 100u);
  EXPECT_NEAR(s.compute_tracking_us->p50, 50.5, 1e-9);
  EXPECT_NEAR(s.compute_tracking_us->p99, 99.01, 1e-9);
  EXPECT_NEAR(s.compute_tracking_us->max, 100.0, 1e-9);
  ASSERT_TRUE(s.joint_to_events_ms && s.stamp_to_events_ms && s.horizon_round_trip_ms);
  EXPECT_NEAR(s.joint_to_events_ms->p99, 2.0, 1e-9);
  EXPECT_EQ(s.horizon_requests, 29u);
  EXPECT_NEAR(s.horizon_round_trip_ms->p50, 1.5, 1e-9);
  EXPECT_EQ(s.sensed_events_used, kTicks / 10 - 1);
}

TEST(DemoSummary, FitsTheDelayWithoutJointStates) {
  // Delay the replay by 7.34561 ms: the GaitState angles are then the trial 7.34561 ms earlier.
  Logs l = synthetic_logs();
  l.joints.clear();
  const Trial t = sine_trial();
  const TrialResampler trial(t, false);
  std::string states = "locked,joint_seq,stamp_ns,compute_ns,angle0,angle1,angle2,angle3,angle4,angle5\n";
  char buf[64];
  for (int k = 1; k < 200; ++k) {
    states += "1," + std::to_string(k + 1) + "," + std::to_string(kStamp0 + std::int64_t{k} * 10'000'000 - 7'345'610) + ",1000";
    for (int c = 0; c < kChannels; ++c) {
      std::snprintf(buf, sizeof buf, ",%.9f", bridge_angle_rad(trial, 0.01 * k - 0.00734561, c, 0.01));
      states += buf;
    }
    states += "\n";
  }
  l.states = states;
  DemoLogs d = parse(l);
  d.joints = CsvTable();
  const DemoSummary s = summarize(trial, d, options());
  EXPECT_FALSE(s.alignment.from_joints);
  EXPECT_NEAR(static_cast<double>(s.alignment.axis.delay_ns), 7'345'610.0, 20.0);
  EXPECT_LT(s.alignment.rms_deg, 1e-4);
  EXPECT_FALSE(s.sensed_events_used);  // an old log without the column
}

TEST(DemoSummary, AWrongSpeedIsAnInconsistency) {
  const TrialResampler trial(sine_trial(), false);
  SummaryOptions o = options();
  o.speed = 1.1;
  const auto problem = summary_problem(summarize(trial, parse(synthetic_logs()), o));
  ASSERT_TRUE(problem);
  EXPECT_NE(problem->find("do not match the trial"), std::string::npos) << *problem;
}

TEST(DemoSummary, NoLockedEventsIsAProblem) {
  Logs l = synthetic_logs();
  std::string events = l.events.substr(0, l.events.find('\n') + 1);
  const TrialResampler trial(sine_trial(), false);
  l.events = events + "1000,"+ stamp(0) + ",900,0" + std::string(16, ',') + "\n";
  const auto problem = summary_problem(summarize(trial, parse(l), options()));
  ASSERT_TRUE(problem);
  EXPECT_EQ(*problem, "no locked gait_events arrived");
}

TEST(DemoSummary, BadInputIsAClearError) {
  auto message = [](const std::string& text) {
    try {
      const DemoLogs d = [&] {
        DemoLogs x = parse(synthetic_logs());
        x.states = CsvTable::parse(text, "states.csv");
        return x;
      }();
      summarize(TrialResampler(sine_trial(), false), d, options());
    } catch (const DemoInputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string header = "locked,joint_seq,stamp_ns,compute_ns,angle0,angle1,angle2,angle3,angle4,angle5\n";
  EXPECT_NE(message(header + "1,1,5,10,0,0,0,0,0\n").find("states.csv line 2: fewer cells"), std::string::npos);
  EXPECT_NE(message(header + "1,1,5,10,0,0,0,0,0,0,0\n").find("more cells"), std::string::npos);
  EXPECT_NE(message(header + "1,1,5,ten,0,0,0,0,0,0\n").find("line 2, column compute_ns: not an integer"),
            std::string::npos);
  EXPECT_NE(message("locked,stamp_ns\n1,5\n").find("no column 'compute_ns'"), std::string::npos);
  EXPECT_THROW(CsvTable::read("/nonexistent/states.csv", true), DemoInputError);
  EXPECT_TRUE(CsvTable::read("/nonexistent/joints.csv", false).empty());
}

}  // namespace
}  // namespace gaitcast::demo

// The encoder-bridge's simulated foot sensor, in-process (no DDS): reports come on the first
// tick at or after their arrival (causal), stamped with the recorded instant on the tick clock
// (the clock of the JointState stamps); a looping source repeats its events every loop with
// other misses; a replayed trial's _events.csv is used; bad events.* keys are refused by name.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>

#include "runtime/config_schema.hpp"
#include "data/synth.hpp"
#include "data/trial_io.hpp"
#include "encoder_bridge/bridge_config.hpp"
#include "encoder_bridge/replay_source.hpp"
#include "encoder_bridge/simulated_foot_sensor.hpp"
#include "encoder_bridge/synthetic_source.hpp"

namespace gaitcast::bridge {
namespace {

constexpr std::int64_t kT0 = 7'000'000'000;  // CLOCK_MONOTONIC of tick 0
constexpr std::int64_t kPeriod = 10'000'000;  // 100 Hz

std::vector<EventReport> run(EventSource& s, std::uint64_t ticks, std::map<std::size_t, std::uint64_t>* tick_of = nullptr) {
  std::vector<EventReport> all;
  for (std::uint64_t t = 0; t < ticks; ++t) {
    const std::size_t before = all.size();
    s.poll(t, kT0 + static_cast<std::int64_t>(t) * kPeriod, all);
    if (tick_of)
      for (std::size_t i = before; i < all.size(); ++i) (*tick_of)[i] = t;
  }
  return all;
}

SynthConfig walk(double duration_s) {
  SynthConfig c;
  c.rate_hz = 100.0;
  c.duration_s = duration_s;
  return c;
}

TEST(BridgeFootSensor, ReportsAreCausalAndStampedAtTheRecordedInstantOnTheTickClock) {
  SyntheticSource source(random_subject("synth01", 1), walk(20.0), false, false);
  const RecordedEvents* rec = source.recorded_events();
  ASSERT_NE(rec, nullptr);
  EventSensorConfig cfg;
  cfg.events = {GaitEvent::IC, GaitEvent::TO};
  cfg.delay_s = 0.037;
  SimulatedFootSensor sensor(*rec, cfg, 1.0, 0.9, 0, "sim");
  std::map<std::size_t, std::uint64_t> tick_of;
  const auto reports = run(sensor, 2000, &tick_of);
  std::size_t expected = 0;
  for (const EventMark& m : rec->marks) expected += (m.event == GaitEvent::IC || m.event == GaitEvent::TO) ? 1 : 0;
  ASSERT_GT(expected, 40u);
  ASSERT_EQ(reports.size(), expected);  // no miss, no false report, no jitter: every one, once
  std::size_t k = 0;
  for (const EventMark& m : rec->marks) {
    if (m.event != GaitEvent::IC && m.event != GaitEvent::TO) continue;
    const EventReport& r = reports[k];
    EXPECT_EQ(r.leg, m.leg);
    EXPECT_EQ(r.event, m.event);
    EXPECT_DOUBLE_EQ(r.confidence, 0.9);
    EXPECT_NEAR(static_cast<double>(r.stamp_ns - kT0) * 1e-9, m.time_s, 1e-6) << "report " << k;
    // Returned on the first tick at or after the arrival (stamp + delay), not before.
    const double tick_s = static_cast<double>(tick_of[k]) * 0.01;
    EXPECT_GE(tick_s + 1e-9, m.time_s + cfg.delay_s);
    EXPECT_LT(tick_s, m.time_s + cfg.delay_s + 0.01 + 1e-9);
    ++k;
  }
}

TEST(BridgeFootSensor, ALoopingSourceRepeatsItsEventsEveryLoopWithOtherMisses) {
  SyntheticSource source(random_subject("synth01", 1), walk(6.0), false, true);
  const RecordedEvents* rec = source.recorded_events();
  ASSERT_GT(rec->loop_period_s, 4.0);
  EventSensorConfig cfg;
  cfg.events = {GaitEvent::IC};
  cfg.miss = 0.3;
  SimulatedFootSensor sensor(*rec, cfg, 1.0, 1.0, 3, "sim");
  const auto ticks = static_cast<std::uint64_t>(std::floor(3.0 * rec->loop_period_s / rec->step_s));
  const auto reports = run(sensor, ticks);
  std::vector<std::vector<double>> per_loop(3);
  for (std::size_t i = 0; i < reports.size(); ++i) {
    const double t = static_cast<double>(reports[i].stamp_ns - kT0) * 1e-9;
    if (i > 0) {
      EXPECT_GE(reports[i].stamp_ns, reports[i - 1].stamp_ns);  // no jitter: in order
    }
    const auto loop = static_cast<std::size_t>(t / rec->loop_period_s);
    ASSERT_LT(loop, 3u);
    per_loop[loop].push_back(std::fmod(t, rec->loop_period_s));
  }
  for (const auto& l : per_loop) EXPECT_GT(l.size(), 3u);
  EXPECT_NE(per_loop[0], per_loop[1]) << "each loop has its own misses";
}

TEST(BridgeFootSensor, FastReplayCompressesTheStampsBySpeed) {
  SyntheticSource source(random_subject("synth01", 1), walk(10.0), false, false);
  RecordedEvents rec = *source.recorded_events();
  rec.step_s *= 2.0;  // as ReplaySource at speed 2: two source seconds per second
  EventSensorConfig cfg;
  cfg.events = {GaitEvent::IC};
  SimulatedFootSensor sensor(rec, cfg, 2.0, 1.0, 0, "sim");
  const auto reports = run(sensor, 400);
  ASSERT_GT(reports.size(), 5u);
  std::size_t k = 0;
  for (const EventMark& m : rec.marks) {
    if (m.event != GaitEvent::IC || k >= reports.size()) continue;
    EXPECT_NEAR(static_cast<double>(reports[k++].stamp_ns - kT0) * 1e-9, m.time_s / 2.0, 1e-6);
  }
}

TEST(BridgeFootSensor, TheConfigGivesEverySubjectASensorAndRefusesBadKeysByName) {
  BridgeConfig c;
  c.synthetic_subjects = 2;
  c.events_source = "simulated";
  auto pipelines = make_pipelines(c);
  ASSERT_EQ(pipelines.size(), 2u);
  for (const auto& p : pipelines) ASSERT_NE(p->event_source(), nullptr);
  c.events_source = "none";
  EXPECT_EQ(make_pipelines(c)[0]->event_source(), nullptr);

  c.events_source = "simulated";
  c.events_kinds = "IC,XX";
  try {
    validate(c);
    FAIL() << "unknown kind accepted";
  } catch (const runtime::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("events.kinds"), std::string::npos) << e.what();
  }
  c.events_kinds = "IC,IC";
  EXPECT_THROW(validate(c), runtime::ConfigError);
}

TEST(BridgeFootSensor, AReplayedTrialUsesItsEventsFileFromItsFirstSample) {
  const SynthTrial st = synthesize_walk(random_subject("r1", 2), walk(8.0));
  Trial trial = st.trial;
  const double t0 = 3.25;  // a recording that does not start at 0
  for (Eigen::Index i = 0; i < trial.samples(); ++i) trial.time_s(i) += t0;
  for (EventMark& m : trial.events) m.time_s += t0;
  ReplaySource replay(trial, "r1", 100.0, 1.0, false);
  const RecordedEvents* rec = replay.recorded_events();
  ASSERT_EQ(rec->marks.size(), st.trial.events.size());
  for (std::size_t i = 0; i < rec->marks.size(); ++i) EXPECT_NEAR(rec->marks[i].time_s, st.trial.events[i].time_s, 1e-9);
}

}  // namespace
}  // namespace gaitcast::bridge

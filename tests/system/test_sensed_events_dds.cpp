// Foot-sensor events (gaitcast/sensed_events) through the real services: (a) the bridge's
// simulated foot sensor on a synthetic walk makes GaitState.sensed_events_used grow, the
// prediction service's events carry the estimator's G9 offsets and G11 sensed timing, and the
// IC/TO events the controller receives are at least as accurate as without the sensor; (b) bad sensor samples are refused
// and counted under their reason, and the estimator neither dies nor diverges.
//
// Domain 219 for both tests (the only free system-test id): ctest runs them one at a time
// (RESOURCE_LOCK in CMakeLists.txt) and each stops every process it started.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <thread>

#include "svc/conversions.hpp"
#include "dds/topic_names.hpp"
#include "dds/writer.hpp"
#include "model/model_io.hpp"
#include "joint_injector.hpp"
#include "system_support.hpp"

namespace gaitcast::system_test {
namespace {

constexpr int kDomain = 219;
constexpr double kWalkS = 10.0;

struct SensorRun {
  std::vector<msg::GaitState> states;
  std::vector<msg::GaitEvents> events;
  std::int64_t t0_ns = 0;  // CLOCK_MONOTONIC of the bridge's tick 0
  std::optional<msg::ServiceStatus> estimator_status;
  std::string estimator_log;
};

bridge::BridgeConfig walk_config(bool sensor) {
  bridge::BridgeConfig c;
  c.duration_s = kWalkS;
  c.synthetic_subjects = 1;
  if (sensor) {
    c.events_source = "simulated";
    c.events_kinds = "IC,TO";
    c.events_delay_s = 0.01;
    c.events_jitter_s = 0.005;
    c.events_miss = 0.05;
  }
  return c;
}

SensorRun run_walk(bool sensor) {
  SensorRun run;
  Launcher launch(kDomain, sensor ? "sensed-on" : "sensed-off");
  Observer observer(kDomain);
  auto prediction = launch.prediction();
  auto estimator = launch.estimator();
  EXPECT_TRUE(observer.wait_for_state_writer(10s)) << estimator->log();
  EXPECT_TRUE(observer.wait_for_events_writer(10s)) << prediction->log();
  std::this_thread::sleep_for(500ms);  // estimator <-> prediction discovery
  std::vector<std::string> args{"--duration", std::to_string(kWalkS), "--set", "bridge.wait_for_readers=1", "--set",
                                "bridge.wait_timeout_s=10"};
  if (sensor) {
    for (const char* kv : {"events.source=simulated", "events.kinds=IC,TO", "events.delay_s=0.01", "events.jitter_s=0.005",
                           "events.miss=0.05"}) {
      args.push_back("--set");
      args.push_back(kv);
    }
  }
  auto bridge = launch.bridge(args);
  EXPECT_EQ(bridge->wait(std::chrono::seconds(static_cast<int>(kWalkS) + 15)), std::optional<int>(0)) << bridge->log();
  std::this_thread::sleep_for(300ms);
  run.states = observer.states("synth01");
  run.events = observer.events("synth01");
  EXPECT_TRUE(observer.wait_status("estimator", "main", [](const msg::ServiceStatus&) { return true; }, 5s));
  run.estimator_status = observer.status("estimator");
  prediction->signal(SIGTERM);
  estimator->signal(SIGTERM);
  EXPECT_EQ(estimator->wait(10s), std::optional<int>(0)) << estimator->log();
  EXPECT_EQ(prediction->wait(10s), std::optional<int>(0)) << prediction->log();
  run.estimator_log = estimator->log();
  // Tick 0's time from any state: stamp = due(joint_seq - 1) - filter delay (joint_pipeline.hpp).
  const auto pipelines = bridge::make_pipelines(walk_config(sensor));
  if (!run.states.empty()) {
    const auto& s = run.states.front();
    run.t0_ns = s.stamp_ns() + pipelines[0]->delay_ns() - static_cast<std::int64_t>(s.joint_seq() - 1) * 10'000'000;
  }
  return run;
}

/// |predicted - true| of every true event of `kind` after the lock-on (from 2 s), by the latest
/// locked GaitEvents 0.2 s (within 50 ms) before it, ms.
std::vector<double> event_errors_ms(const SensorRun& run, GaitEvent kind) {
  const auto pipelines = bridge::make_pipelines(walk_config(false));
  const bridge::RecordedEvents* truth = pipelines[0]->source().recorded_events();
  std::vector<double> errors;
  for (const EventMark& m : truth->marks) {
    if (m.event != kind || m.time_s < 2.0 || m.time_s > kWalkS - 0.5) continue;
    const std::int64_t t_true = run.t0_ns + std::llround(m.time_s * 1e9);
    const msg::GaitEvents* best = nullptr;
    for (const auto& e : run.events) {
      if (!e.locked() || e.bridging_gap() || e.stamp_ns() > t_true - 200'000'000) continue;
      if (!best || e.stamp_ns() > best->stamp_ns()) best = &e;
    }
    if (!best || best->stamp_ns() < t_true - 250'000'000) continue;
    const auto& p = best->legs()[static_cast<std::size_t>(m.leg)].events()[static_cast<std::size_t>(kind)];
    errors.push_back(std::abs(static_cast<double>(p.predicted_stamp_ns() - t_true)) * 1e-6);
  }
  return errors;
}

double median(std::vector<double> x) {
  std::sort(x.begin(), x.end());
  return x.empty() ? NAN : x[x.size() / 2];
}

TEST(SensedEventsDds, SimulatedFootSensorIsUsedAndTheControllersEventsAreAtLeastAsAccurate) {
  const SensorRun off = run_walk(false);
  const SensorRun on = run_walk(true);
  ASSERT_GT(on.states.size(), 500u);
  ASSERT_GT(off.states.size(), 500u);

  // Used, and growing: more than half of the ~30 reported events after the lock-on.
  std::uint64_t used = 0, first_used = 0;
  for (const auto& s : on.states) {
    if (s.sensed_events_used() > 0 && first_used == 0) first_used = s.seq();
    used = std::max<std::uint64_t>(used, s.sensed_events_used());
  }
  EXPECT_GE(used, 15u);
  for (const auto& s : off.states) ASSERT_EQ(s.sensed_events_used(), 0u);
  ASSERT_TRUE(on.estimator_status.has_value());
  EXPECT_NE(on.estimator_status->detail().to_string().find("sensed events used"), std::string::npos)
      << on.estimator_status->detail().to_string();
  // G17: the walk's first reports come before lock-on; the service counts those used at lock-on.
  EXPECT_NE(on.estimator_log.find("of not_tracking fused at lock-on"), std::string::npos) << on.estimator_log;

  // The prediction service predicts from the GaitState's offsets (G9): its events equal the
  // core predictor on the state as received, and some offsets are non-zero.
  const GaitModel model = load_model(model_path());
  Predictor predictor(model);
  std::map<std::uint64_t, const msg::GaitState*> by_seq;
  bool offsets_nonzero = false;
  for (const auto& s : on.states) {
    by_seq[s.seq()] = &s;
    for (double o : s.event_phase_offset()) offsets_nonzero = offsets_nonzero || o != 0.0;
  }
  EXPECT_TRUE(offsets_nonzero);
  // G11: the sensor's stride is known by the end of the walk.
  EXPECT_TRUE(std::isfinite(on.states.back().sensed_stride_s()[0]) && on.states.back().sensed_stride_s()[0] > 0.5)
      << on.states.back().sensed_stride_s()[0];
  // G13: the model's forecast errors on this walk are known by its end (IC and TO, both legs).
  for (int k : {0, 3, 4, 7}) {
    EXPECT_TRUE(std::isfinite(on.states.back().sensed_forecast_bias_s()[static_cast<std::size_t>(k)])) << k;
    EXPECT_TRUE(std::isfinite(on.states.back().sensed_forecast_sd_s()[static_cast<std::size_t>(k)])) << k;
  }
  // G16: the sensor's kinds (IC and TO, seen on the stream) and its reports reach the predictors.
  EXPECT_EQ(on.states.back().sensed_kinds(), 0b1001u);
  for (int k : {0, 3, 4, 7}) EXPECT_TRUE(std::isfinite(on.states.back().sensed_report_age_s()[static_cast<std::size_t>(k)])) << k;
  EXPECT_EQ(off.states.back().sensed_kinds(), 0u);
  int compared = 0;
  for (const auto& ev : on.events) {
    auto it = by_seq.find(ev.state_seq());
    if (!ev.locked() || it == by_seq.end()) continue;
    GaitEstimate est;
    Vector6 angle;
    std::uint8_t valid = 0;
    ASSERT_FALSE(svc::from_msg(*it->second, model.modes(), est, angle, valid).has_value());
    // Set here from the wire, not trusted from from_msg: that is the copy under test (G9
    // offsets, G11 sensed timing relative to the state's time, est.t_s = 0, G13 forecast errors,
    // G16 reports).
    for (int leg = 0; leg < kLegs; ++leg) {
      const auto l = static_cast<std::size_t>(leg);
      for (int e = 0; e < kEvents; ++e) {
        const auto k = static_cast<std::size_t>(leg * kEvents + e);
        est.event_phase_offset[l][static_cast<std::size_t>(e)] = it->second->event_phase_offset()[k];
        est.sensed_timing[l].last_s[static_cast<std::size_t>(e)] = -it->second->sensed_event_age_s()[k];
        est.sensed_timing[l].forecast_bias_s[static_cast<std::size_t>(e)] = it->second->sensed_forecast_bias_s()[k];
        est.sensed_timing[l].forecast_sd_s[static_cast<std::size_t>(e)] = it->second->sensed_forecast_sd_s()[k];
        est.sensed_timing[l].reported_s[static_cast<std::size_t>(e)] = -it->second->sensed_report_age_s()[k];  // G16
        est.sensed_timing[l].reports[static_cast<std::size_t>(e)] = (it->second->sensed_kinds() >> e) & 1u;
      }
      est.sensed_timing[l].stride_s = it->second->sensed_stride_s()[l];
      est.sensed_timing[l].stride_std_s = it->second->sensed_stride_std_s()[l];
    }
    EventPrediction want;
    predictor.predict_events(est, want);
    for (int leg = 0; leg < kLegs; ++leg) {  // the published phase counts from the sensed IC (G9)
      const double p = est.phase_from_ic(static_cast<Leg>(leg));
      ASSERT_TRUE(close(ev.legs()[static_cast<std::size_t>(leg)].phase(), p - std::floor(p))) << "state " << ev.state_seq();
    }
    for (int leg = 0; leg < kLegs; ++leg)
      for (int e = 0; e < kEvents; ++e) {
        const auto& w = want.legs[static_cast<std::size_t>(leg)][static_cast<std::size_t>(e)];
        const auto& got = ev.legs()[static_cast<std::size_t>(leg)].events()[static_cast<std::size_t>(e)];
        ASSERT_TRUE(close(got.time_to_next_s(), w.time_to_s)) << "state " << ev.state_seq() << " leg " << leg << " event " << e;
      }
    ++compared;
  }
  EXPECT_GT(compared, 300);

  // The controller's IC and TO events (the sensed kinds), 0.2 s ahead, against the walk's truth.
  // IC is already within 2 ms of the truth on this walk, below the sensor's own 5 ms jitter, so
  // it may not improve; G13 (the forecast errors, which carry that jitter) costs it about 1 ms
  // here (docs/method.md G13): it must stay within half the jitter, 2.5 ms.
  std::vector<double> pooled_off, pooled_on;
  std::map<GaitEvent, std::pair<double, double>> medians;
  for (GaitEvent kind : {GaitEvent::IC, GaitEvent::TO}) {
    const std::vector<double> e_off = event_errors_ms(off, kind), e_on = event_errors_ms(on, kind);
    ASSERT_GE(e_off.size(), 8u);
    ASSERT_GE(e_on.size(), 8u);
    medians[kind] = {median(e_off), median(e_on)};
    pooled_off.insert(pooled_off.end(), e_off.begin(), e_off.end());
    pooled_on.insert(pooled_on.end(), e_on.begin(), e_on.end());
    std::printf("%s |error| 0.2 s ahead: median %.2f ms without the sensor (n %zu), %.2f ms with it (n %zu)\n",
                to_string(kind), median(e_off), e_off.size(), median(e_on), e_on.size());
  }
  EXPECT_LE(median(pooled_on), median(pooled_off)) << "the sensed events, pooled, at least as accurate";
  EXPECT_LT(medians[GaitEvent::TO].second, medians[GaitEvent::TO].first);
  EXPECT_LE(medians[GaitEvent::IC].second, medians[GaitEvent::IC].first + 2.5);
  std::printf("%llu events used\n", static_cast<unsigned long long>(used));
}

// ---------------------------------------------------------------------------------------------

class EventWriter {
 public:
  explicit EventWriter(const dds::ParticipantPtr& p) : topic_(p, dds::kSensedEventTopic), writer_(topic_, dds::StreamKind::kEvent) {}
  bool wait_for_estimator(std::chrono::milliseconds timeout) { return writer_.wait_for_readers(1, timeout); }
  void send(const std::string& subject, std::int64_t stamp_ns, Leg leg = Leg::Left, GaitEvent ev = GaitEvent::IC,
            double confidence = 1.0) {
    msg::SensedGaitEvent m;
    svc::to_msg(subject, "system-test", stamp_ns, leg, ev, confidence, m);
    writer_.write(m);
  }
  void send_raw(const msg::SensedGaitEvent& m) { writer_.write(m); }

 private:
  dds::Topic<msg::SensedGaitEventPubSubType> topic_;
  dds::Writer<msg::SensedGaitEventPubSubType> writer_;
};

/// The stamp of the left leg's latest true initial contact at or before `stamp_ns`.
std::int64_t last_true_ic(const JointInjector& inj, std::int64_t stamp_ns) {
  const double s = inj.truth_at(stamp_ns).s_l;
  std::int64_t t = stamp_ns;
  while (std::floor(inj.truth_at(t - 1'000'000).s_l) == std::floor(s)) t -= 1'000'000;
  return t;
}

TEST(SensedEventsDds, BadSensorSamplesAreRefusedAndCountedAndTheEstimatorKeepsTracking) {
  Launcher launch(kDomain, "sensed-bad");
  Observer observer(kDomain);
  auto estimator = launch.estimator();
  JointInjector injector(observer.participant());
  EventWriter events(observer.participant());
  ASSERT_TRUE(injector.wait_for_estimator(10s)) << estimator->log();
  ASSERT_TRUE(events.wait_for_estimator(10s)) << estimator->log();
  ASSERT_TRUE(observer.wait_for_state_writer(10s));
  auto count = [&](const char* reason) { return observer.reason_count("estimator", reason); };
  // ServiceStatus.detail "..., N sensed events used" (absent while N = 0).
  auto used = [&]() -> std::uint64_t {
    auto s = observer.status("estimator");
    if (!s) return 0;
    const std::string d = s->detail().to_string();
    const auto pos = d.find(" sensed events used");
    return pos == std::string::npos ? 0 : std::stoull(d.substr(d.rfind(", ", pos) + 2));
  };
  auto reaches = [&](const char* reason, std::uint64_t n) { return wait_until([&] { return count(reason) >= n; }, 5s); };

  // Before any joint sample: no subject, no clock. Sent until counted: the writer may match the
  // estimator's reader before that reader has matched it (asymmetric discovery), and a volatile
  // reader does not receive what was written before.
  int polls = 0;
  ASSERT_TRUE(wait_until([&] {
    if (polls++ % 20 == 0) events.send("synth01", 1);  // every 200 ms
    return count("event_unknown_subject") >= 1;
  }, 10s)) << estimator->log();
  // Settled once two more status samples have come (every report in flight is counted by then).
  const std::uint64_t status_seq = observer.status("estimator")->seq();
  ASSERT_TRUE(wait_until([&] { return observer.status("estimator")->seq() >= status_seq + 2; }, 5s));
  const std::uint64_t unknown_before = count("event_unknown_subject");

  // Lock on (2.5 s of walk), then stop just after a true initial contact of the left leg.
  injector.publish_good(250);
  while (true) {
    const std::int64_t now = injector.last().stamp_ns();
    if (now - last_true_ic(injector, now) >= 30'000'000 && now - last_true_ic(injector, now) < 60'000'000) break;
    injector.publish_good(1);
  }
  ASSERT_TRUE(wait_until([&] { auto s = observer.states("synth01"); return !s.empty() && s.back().locked(); }, 5s));
  const std::int64_t ic = last_true_ic(injector, injector.last().stamp_ns());

  events.send("synth01", ic);  // a good one
  ASSERT_TRUE(wait_until([&] { return used() == 1; }, 5s)) << estimator->log();
  injector.publish_good(1);  // the next state says so
  ASSERT_TRUE(wait_until([&] { auto s = observer.states("synth01"); return s.back().sensed_events_used() == 1; }, 5s));
  events.send("synth01", ic);                         // the same report twice
  events.send("synth01", ic - 100'000'000);           // before the one already used
  events.send("synth01", ic + 10'000'000, Leg::Left, GaitEvent::IC, std::numeric_limits<double>::quiet_NaN());
  events.send("synth01", ic + 3'600'000'000'000LL);   // an hour ahead: not this stream's clock
  events.send("synth01", std::numeric_limits<std::int64_t>::min());
  events.send("synth01", injector.last().stamp_ns() + 1'000'000'000);  // 1 s ahead: implausible
  events.send("synth01", injector.last().stamp_ns() - 2'000'000'000);  // 2 s old: late
  events.send("nobody", ic);
  events.send("", ic);
  msg::SensedGaitEvent bad_enum;
  svc::to_msg("synth01", "system-test", ic, Leg::Left, GaitEvent::IC, 1.0, bad_enum);
  bad_enum.leg(static_cast<msg::SensedLeg>(7));
  events.send_raw(bad_enum);
  EXPECT_TRUE(reaches("event_duplicate", 1)) << estimator->log();
  EXPECT_TRUE(reaches("event_out_of_order", 1));
  EXPECT_TRUE(reaches("event_non_finite", 1));
  EXPECT_TRUE(reaches("event_clock_mismatch", 2));
  EXPECT_TRUE(reaches("event_implausible", 1));
  EXPECT_TRUE(reaches("event_late", 1));
  EXPECT_TRUE(reaches("event_unknown_subject", unknown_before + 1));
  EXPECT_TRUE(reaches("bad_id", 1));
  EXPECT_TRUE(reaches("event_malformed", 1));

  // A burst of false contacts while walking on: 40 reports of every kind and leg, 20 ms apart
  // mid-stride. Each is refused (too soon after the last, or outside the gate) or, rarely,
  // fused within the gate; none may throw the estimator off.
  const std::uint64_t counted_before = observer.status("estimator")->rejected();
  injector.publish_good(40);
  for (int i = 0; i < 40; ++i) {
    injector.publish_good(2);
    events.send("synth01", injector.last().stamp_ns() - 5'000'000, i % 2 ? Leg::Right : Leg::Left,
                static_cast<GaitEvent>(i % 4));
  }
  injector.publish_good(300);
  ASSERT_TRUE(wait_until([&] { return observer.status("estimator")->rejected() - counted_before + used() - 1 == 40; }, 5s))
      << "every burst report counted once\n" << estimator->log();
  std::printf("burst of 40 false contacts: %llu fused, the rest refused\n", static_cast<unsigned long long>(used() - 1));
  const auto states = observer.states("synth01");
  ASSERT_FALSE(states.empty());
  const auto& last = states.back();
  EXPECT_TRUE(last.locked());
  for (const auto& s : states) {
    ASSERT_TRUE(std::isfinite(s.v_hz()) && std::isfinite(s.s_l()));
    if (s.stamp_ns() > ic) {
      EXPECT_FALSE(s.reinitialized()) << "re-initialized at state " << s.seq();
    }
  }
  // Still on the true phase at the end.
  const double err = last.s_l() - injector.truth_at(last.stamp_ns()).s_l;
  EXPECT_LT(std::abs(err - std::round(err)), 0.03);
  EXPECT_TRUE(estimator->running()) << estimator->log();
  estimator->signal(SIGTERM);
  EXPECT_EQ(estimator->wait(10s), std::optional<int>(0)) << estimator->log();
}

}  // namespace
}  // namespace gaitcast::system_test

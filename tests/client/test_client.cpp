// gaitcast::client::Client and its C API: every status against stand-ins (no services:
// absent, not locked, ok, stale, timed out, closed, filtered by subject), then against the
// three real services (ok events and callbacks, horizons, state, health, unknown subject).
// Domains 120-122 (tests/client/CMakeLists.txt).
#include <gaitcast/client.h>
#include <gaitcast/client.hpp>
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "dds/topic_names.hpp"
#include "dds/writer.hpp"
#include "system_support.hpp"

namespace gaitcast::system_test {
namespace {

namespace gc = gaitcast::client;

gc::Options options(int domain, const std::string& subject = "synth01") {
  gc::Options o;
  o.subject = subject;
  o.domain = domain;
  return o;
}

TEST(Client, RefusesBadOptionsAndSaysServiceAbsentWithoutServices) {
  EXPECT_THROW(gc::Client(options(120, "")), gc::ClientError);
  EXPECT_THROW(gc::Client(options(120, "a'b")), gc::ClientError);  // goes into a filter expression
  EXPECT_THROW(gc::Client(options(233)), gc::ClientError);

  gc::Client client(options(120));
  EXPECT_EQ(client.latest_events().status, gc::Status::kServiceAbsent);
  EXPECT_EQ(client.gait_state().status, gc::Status::kServiceAbsent);
  EXPECT_EQ(client.horizon({0.1}).status, gc::Status::kServiceAbsent);
  EXPECT_EQ(client.service_health("prediction").status, gc::Status::kServiceAbsent);
  EXPECT_FALSE(client.wait_for_service(100ms));
  std::atomic<int> done{0};
  std::thread::id callback_thread;
  client.horizon_async({0.1}, [&](const gc::Result<gc::Horizon>& r) {
    callback_thread = std::this_thread::get_id();
    EXPECT_EQ(r.status, gc::Status::kServiceAbsent);
    ++done;
  });
  ASSERT_TRUE(wait_until([&] { return done == 1; }, 5s));
  EXPECT_NE(callback_thread, std::this_thread::get_id());
  EXPECT_EQ(client.counters().requests, 0u);  // nothing was sent

  // The C API: error codes, never a crash.
  gaitcast_client_options o;
  EXPECT_EQ(gaitcast_client_options_init(nullptr, "x"), GAITCAST_INVALID_ARGUMENT);
  ASSERT_EQ(gaitcast_client_options_init(&o, "bad subject"), GAITCAST_OK);
  o.domain = 120;
  gaitcast_client* c = nullptr;
  EXPECT_EQ(gaitcast_client_create(&o, &c), GAITCAST_CREATE_FAILED);
  EXPECT_EQ(c, nullptr);
  EXPECT_NE(std::string(gaitcast_client_last_error()).find("bad subject"), std::string::npos);
  ASSERT_EQ(gaitcast_client_options_init(&o, "synth01"), GAITCAST_OK);
  o.domain = 120;
  ASSERT_EQ(gaitcast_client_create(&o, &c), GAITCAST_OK);
  gaitcast_events ev;
  EXPECT_EQ(gaitcast_client_latest_events(c, &ev), GAITCAST_SERVICE_ABSENT);
  EXPECT_EQ(gaitcast_client_latest_events(c, nullptr), GAITCAST_INVALID_ARGUMENT);
  EXPECT_STREQ(gaitcast_status_name(GAITCAST_SERVICE_ABSENT), "service absent");
  gaitcast_client_destroy(c);
}

TEST(Client, EventsFreshnessAndTimeoutsAgainstStandIns) {
  const int domain = 121;
  auto participant = test_participant(domain, "client-stand-ins");
  dds::Topic<msg::GaitEventsPubSubType> events_topic(participant, dds::kGaitEventsTopic);
  dds::Writer<msg::GaitEventsPubSubType> events_writer(events_topic, dds::StreamKind::kEstimate);
  // A prediction service that never answers.
  dds::Topic<msg::HorizonRequestPubSubType> rq(participant, dds::kHorizonRequestTopic);
  dds::Topic<msg::HorizonReplyPubSubType> rp(participant, dds::kHorizonReplyTopic);
  std::atomic<int> requests{0};
  dds::Replier<msg::HorizonRequestPubSubType, msg::HorizonReplyPubSubType> silent(rq, rp, [&](auto&&) { ++requests; });

  gc::Options o = options(domain);
  o.stale_after = 300ms;
  auto client = std::make_unique<gc::Client>(o);
  ASSERT_TRUE(client->wait_for_service(10s));
  EXPECT_EQ(client->latest_events().status, gc::Status::kNoEstimate);
  std::atomic<int> callbacks{0};
  std::atomic<std::uint64_t> last_seq{0};
  client->on_events([&](const gc::Events& e) {
    last_seq = e.seq;
    ++callbacks;
  });

  auto write = [&](const std::string& subject, std::uint64_t seq, bool locked) {
    msg::GaitEvents e;
    e.subject_id(subject);
    e.seq(seq);
    e.locked(locked);
    e.legs()[1].phase(0.25);
    e.legs()[1].events()[3].available(true);
    e.legs()[1].events()[3].time_to_next_s(0.4);
    ASSERT_EQ(events_writer.write(e), dds::WriteStatus::kOk);
  };
  write("synth01", 1, false);
  ASSERT_TRUE(wait_until([&] { return client->latest_events().status == gc::Status::kNotLocked; }, 5s));
  write("other", 2, true);  // another subject: filtered out
  write("synth01", 3, true);
  ASSERT_TRUE(wait_until([&] { return client->latest_events().ok(); }, 5s));
  const auto r = client->latest_events();
  EXPECT_EQ(r.value.seq, 3u);
  EXPECT_DOUBLE_EQ(r.value.legs[gc::kRight].phase, 0.25);
  EXPECT_TRUE(r.value.legs[gc::kRight].events[gc::kTO].available);
  EXPECT_DOUBLE_EQ(r.value.legs[gc::kRight].events[gc::kTO].time_to_next_s, 0.4);
  ASSERT_TRUE(wait_until([&] { return last_seq == 3; }, 5s));
  EXPECT_EQ(client->counters().events, 2u);
  ASSERT_TRUE(wait_until([&] { return client->latest_events().status == gc::Status::kStale; }, 5s));
  EXPECT_EQ(client->latest_events().value.seq, 3u);  // the old data comes along

  const auto t0 = std::chrono::steady_clock::now();
  const auto timed_out = client->horizon({0.1}, gc::kAngle, 200ms);
  EXPECT_EQ(timed_out.status, gc::Status::kTimedOut);
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 200ms);
  EXPECT_TRUE(wait_until([&] { return requests == 1; }, 5s));
  EXPECT_EQ(client->counters().timeouts, 1u);

  // Async: the first times out on the request thread (or is closed, had the thread not picked it
  // up before the destructor ran), the second is closed by the destructor.
  std::vector<gc::Status> async;
  std::mutex m;
  for (int i = 0; i < 2; ++i) {
    client->horizon_async({0.1}, [&](const gc::Result<gc::Horizon>& h) {
      std::lock_guard<std::mutex> lock(m);
      async.push_back(h.status);
    }, gc::kAngle, 300ms);
  }
  std::this_thread::sleep_for(50ms);  // not a wait for a condition: either outcome is checked below
  client.reset();
  ASSERT_EQ(async.size(), 2u);
  EXPECT_TRUE(async[0] == gc::Status::kTimedOut || async[0] == gc::Status::kClosed) << to_string(async[0]);
  EXPECT_EQ(async[1], gc::Status::kClosed);
}

TEST(Client, LiveServicesGiveEventsHorizonsStateAndHealth) {
  const int domain = 122;
  Launcher launch(domain, "client");
  auto prediction = launch.prediction();
  auto estimator = launch.estimator();
  gc::Client client(options(domain));
  ASSERT_TRUE(client.wait_for_service(15s));
  gc::Client stranger(options(domain, "nobody"));
  auto bridge = launch.bridge({"--duration", "6", "--set", "bridge.wait_for_readers=1"});

  std::atomic<int> ok_callbacks{0};
  client.on_events([&](const gc::Events& e) { ok_callbacks += e.locked ? 1 : 0; });
  ASSERT_TRUE(wait_until([&] { return client.latest_events().ok(); }, 20s)) << to_string(client.latest_events().status);
  ASSERT_TRUE(wait_until([&] { return ok_callbacks >= 20; }, 10s));

  const auto h = client.horizon({0.1, 0.5}, gc::kAngle | gc::kVelocity | gc::kAcceleration | gc::kJerk, 2s);
  ASSERT_EQ(h.status, gc::Status::kOk) << h.detail;
  ASSERT_EQ(h.value.points.size(), 2u);
  EXPECT_DOUBLE_EQ(h.value.points[1].horizon_s, 0.5);
  EXPECT_EQ(h.value.points[1].target_stamp_ns, h.value.state_stamp_ns + 500'000'000);
  EXPECT_EQ(h.value.signal_mask, 15u);
  EXPECT_TRUE(h.value.locked);
  for (int j = 0; j < gc::kJointCount; ++j) {
    EXPECT_TRUE(h.value.angle_valid[static_cast<std::size_t>(j)]);
    EXPECT_GT(h.value.points[0].angle_std_rad[static_cast<std::size_t>(j)], 0.0);
  }
  EXPECT_GT(h.value.round_trip_ns, 0);

  std::atomic<int> async_ok{0};
  client.horizon_async({0.2}, [&](const gc::Result<gc::Horizon>& r) { async_ok += r.ok() && r.value.points.size() == 1; });
  ASSERT_TRUE(wait_until([&] { return async_ok == 1; }, 5s));

  const auto state = client.gait_state();
  ASSERT_EQ(state.status, gc::Status::kOk) << state.detail;
  EXPECT_EQ(state.value.mode, gc::EstimatorMode::kTracking);
  EXPECT_GT(state.value.v_hz, 0.3);
  EXPECT_EQ(stranger.horizon({0.1}).status, gc::Status::kUnknownSubject);
  EXPECT_EQ(stranger.latest_events().status, gc::Status::kNoEstimate);  // writer matched, nothing for "nobody"
  for (const char* service : {"encoder-bridge", "estimator", "prediction"}) {
    ASSERT_TRUE(wait_until([&] { return client.service_health(service).ok(); }, 5s)) << service;
  }
  EXPECT_EQ(client.service_health("prediction").value.health, gc::Health::kOk);

  // In-process C API on the same services.
  gaitcast_client_options o;
  ASSERT_EQ(gaitcast_client_options_init(&o, "synth01"), GAITCAST_OK);
  o.domain = domain;
  gaitcast_client* c = nullptr;
  ASSERT_EQ(gaitcast_client_create(&o, &c), GAITCAST_OK);
  // Its events reader can match before its request/reply pair does; horizons need both.
  ASSERT_EQ(gaitcast_client_wait_for_service(c, 15000), GAITCAST_OK);
  gaitcast_events ev;
  EXPECT_TRUE(wait_until([&] { return gaitcast_client_latest_events(c, &ev) == GAITCAST_OK; }, 10s));
  EXPECT_TRUE(ev.locked);
  static gaitcast_horizon ch;
  const double ahead[2] = {0.1, 0.3};
  EXPECT_EQ(gaitcast_client_horizon(c, ahead, 2, GAITCAST_SIGNAL_ANGLE, 2000, &ch), GAITCAST_OK) << ch.detail;
  EXPECT_EQ(ch.count, 2u);
  EXPECT_DOUBLE_EQ(ch.points[1].horizon_s, 0.3);
  gaitcast_client_destroy(c);
  // EXCLUSIVE ownership reaches DDS: its readers cannot match these SHARED writers.
  o.exclusive_ownership = 1;
  ASSERT_EQ(gaitcast_client_create(&o, &c), GAITCAST_OK);
  gc::Client shared_after(options(domain));
  ASSERT_TRUE(wait_until([&] { return shared_after.latest_events().ok(); }, 10s));
  EXPECT_EQ(gaitcast_client_latest_events(c, &ev), GAITCAST_SERVICE_ABSENT);
  gaitcast_client_destroy(c);

  // The walk ends after --duration: the events go stale.
  EXPECT_EQ(bridge->wait(20s), std::optional<int>(0)) << bridge->log();
  EXPECT_TRUE(wait_until([&] { return client.latest_events().status == gc::Status::kStale; }, 5s));
  for (auto* p : {&estimator, &prediction}) {
    (*p)->signal(SIGINT);
    EXPECT_EQ((*p)->wait(10s), std::optional<int>(0)) << (*p)->log();
  }
}

}  // namespace
}  // namespace gaitcast::system_test

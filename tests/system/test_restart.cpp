// Crash and restart: SIGKILL the estimator mid-walk. The prediction service keeps running and
// answers "estimate stale" (never old data as if fresh); the restarted estimator re-locks.
// The /dev/shm side of a kill and restart, for every service, is in test_crashes.cpp.
#include <gtest/gtest.h>

#include <thread>

#include "runtime/clock.hpp"
#include "system_support.hpp"

namespace gaitcast::system_test {
namespace {

TEST(Restart, AKilledEstimatorRelocksAfterRestartWhilePredictionReportsStale) {
  const int domain = 201;
  Launcher launch(domain, "restart");
  Observer observer(domain);
  const std::vector<std::string> shm;  // default transports (UDP)
  auto prediction = launch.prediction(shm);
  auto estimator = launch.estimator(shm);
  ASSERT_TRUE(observer.wait_for_state_writer(10s)) << estimator->log();
  ASSERT_TRUE(observer.wait_for_prediction_service(10s)) << prediction->log();
  std::vector<std::string> bridge_args = shm;
  bridge_args.insert(bridge_args.end(), {"--duration", "30", "--set", "bridge.wait_for_readers=1"});
  auto bridge = launch.bridge(bridge_args);

  auto ask_status = [&] {
    auto r = observer.ask("synth01", {0.1}, 15, 1s);
    return r ? std::optional<msg::HorizonReply>(*r) : std::nullopt;
  };
  ASSERT_TRUE(wait_until([&] { auto r = ask_status(); return r && r->status() == msg::REPLY_OK; }, 10s))
      << estimator->log();

  const auto killed_at = std::chrono::steady_clock::now();
  estimator->signal(SIGKILL);
  ASSERT_EQ(estimator->wait(5s), std::optional<int>(128 + SIGKILL));

  // Stale within max_age_s (0.25 s) plus a reply round trip; never ok meanwhile.
  ASSERT_TRUE(wait_until([&] { auto r = ask_status(); return r && r->status() == msg::REPLY_ESTIMATE_STALE; }, 3s));
  const double stale_after_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - killed_at).count();
  EXPECT_LT(stale_after_s, 1.5);
  for (int i = 0; i < 5; ++i) {
    auto r = ask_status();
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status(), msg::REPLY_ESTIMATE_STALE);
    EXPECT_TRUE(r->predictions().empty());
    std::this_thread::sleep_for(50ms);
  }
  EXPECT_TRUE(prediction->running());
  EXPECT_TRUE(bridge->running());

  const auto restarted_at = std::chrono::steady_clock::now();
  auto estimator2 = launch.estimator(shm);
  // Until it locks, replies are stale or "no estimate yet"; never ok with an old estimate.
  bool relocked = false;
  const auto deadline = restarted_at + 10s;
  while (std::chrono::steady_clock::now() < deadline) {
    auto r = ask_status();
    if (r && r->status() == msg::REPLY_OK) {
      EXPECT_LT(r->estimate_age_ns(), 250'000'000);
      EXPECT_TRUE(r->locked());
      relocked = true;
      break;
    }
    if (r) {
      EXPECT_TRUE(r->status() == msg::REPLY_ESTIMATE_STALE || r->status() == msg::REPLY_NO_ESTIMATE_YET) << r->status();
    }
    std::this_thread::sleep_for(50ms);
  }
  const double relock_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - restarted_at).count();
  ASSERT_TRUE(relocked) << estimator2->log();
  RecordProperty("stale_after_kill_s", std::to_string(stale_after_s));
  RecordProperty("relock_after_restart_s", std::to_string(relock_s));
  std::printf("stale %.2f s after the kill; ok again %.2f s after the restart\n", stale_after_s, relock_s);
  EXPECT_LT(relock_s, 5.0) << "start-up + discovery + 0.6 s start-up buffer";

  for (auto* p : {&bridge, &estimator2, &prediction}) {
    (*p)->signal(SIGTERM);
    EXPECT_EQ((*p)->wait(10s), std::optional<int>(0)) << (*p)->log();
  }
}

}  // namespace
}  // namespace gaitcast::system_test

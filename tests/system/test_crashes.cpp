// Crashes (issue 7, item 2; docs/reliability.md "Crashes"): SIGKILL the encoder bridge or the
// prediction service during a walk. The other services keep running; the prediction service
// never answers from an old estimate as if it were fresh (stale once the estimates stop);
// after a restart of the killed service the pipeline answers REPLY_OK again, locked, and the
// times are printed ("CRASH ...") and recorded. The estimator's own kill -9 and restart is
// tests/system/test_restart.cpp. /dev/shm: for each of the three services, the files of a
// killed instance are removed when it restarts, and a clean stop leaves none. Domains 204 and
// 206-209 (system_support.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "system_support.hpp"

namespace gaitcast::system_test {
namespace {

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

std::optional<msg::HorizonReply> ask(Observer& o) { return o.ask("synth01", {0.1}, 15, 1s); }

bool ok_and_fresh(const std::optional<msg::HorizonReply>& r) {
  return r && r->status() == msg::REPLY_OK && r->locked() && !r->bridging_gap() && !r->predictions().empty();
}

/// Kills `victim` after the pipeline answers OK; checks the survivors, how the prediction
/// service answers meanwhile, restarts it and measures until OK again.
struct Pipeline {
  Launcher launch;
  Observer observer;
  std::unique_ptr<Process> prediction, estimator, bridge;

  Pipeline(int domain, const std::string& tag) : launch(domain, tag), observer(domain) {}
  std::vector<std::string> bridge_args() const {
    return {"--duration", "40", "--set", "bridge.wait_for_readers=1"};
  }
  void start() {
    prediction = launch.prediction();
    estimator = launch.estimator();
    ASSERT_TRUE(observer.wait_for_state_writer(10s)) << estimator->log();
    ASSERT_TRUE(observer.wait_for_prediction_service(10s)) << prediction->log();
    bridge = launch.bridge(bridge_args());
    ASSERT_TRUE(wait_until([&] { return ok_and_fresh(ask(observer)); }, 10s)) << estimator->log();
  }
  void stop_all() {
    for (auto* p : {&bridge, &estimator, &prediction}) {
      if (!*p) continue;
      EXPECT_TRUE((*p)->running()) << (*p)->log();
      (*p)->signal(SIGTERM);
      EXPECT_EQ((*p)->wait(10s), std::optional<int>(0)) << (*p)->log();
    }
  }
  std::size_t states() const { return observer.states("synth01").size(); }
};

TEST(Crashes, AKilledBridgeLeavesTheOthersRunningAndStaleAnswersUntilItIsBack) {
  Pipeline p(206, "crash-bridge");
  ASSERT_NO_FATAL_FAILURE(p.start());
  const auto killed_at = std::chrono::steady_clock::now();
  p.bridge->signal(SIGKILL);
  ASSERT_EQ(p.bridge->wait(5s), std::optional<int>(128 + SIGKILL));
  // The estimator bridges the gap by prediction for estimator.bridge_max_s (1 s, flagged
  // bridging_gap), then stops; the prediction service then answers stale. Never fresh.
  double stale_after = -1;
  while (since(killed_at) < 4.0) {
    auto r = ask(p.observer);
    ASSERT_TRUE(r) << "the prediction service must keep answering";
    if (since(killed_at) > 0.1) {
      EXPECT_FALSE(ok_and_fresh(r)) << "an answer from a measured estimate after the kill";
    }
    if (r->status() == msg::REPLY_ESTIMATE_STALE) {
      stale_after = since(killed_at);
      EXPECT_TRUE(r->predictions().empty());
      break;
    }
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_GT(stale_after, 0) << "stale within bridge_max_s + max_age_s";
  EXPECT_LT(stale_after, 1.0 + 0.25 + 1.0);
  EXPECT_TRUE(p.estimator->running()) << p.estimator->log();
  EXPECT_TRUE(p.prediction->running()) << p.prediction->log();

  // Restarted: a new source (seq from 1 again, later stamps) is accepted and locked onto.
  const auto restarted_at = std::chrono::steady_clock::now();
  p.bridge = p.launch.bridge(p.bridge_args(), "bridge-2");
  ASSERT_TRUE(wait_until([&] { return ok_and_fresh(ask(p.observer)); }, 10s)) << p.estimator->log();
  const double ok_after = since(restarted_at);
  std::printf("CRASH bridge: stale %.2f s after kill -9; ok (locked, fresh) %.2f s after the restart\n", stale_after,
              ok_after);
  RecordProperty("stale_after_kill_s", std::to_string(stale_after));
  RecordProperty("ok_after_restart_s", std::to_string(ok_after));
  EXPECT_LT(ok_after, 5.0) << "start-up + discovery + filter settling + 0.6 s start-up buffer";
  EXPECT_EQ(p.observer.reason_count("estimator", "out_of_order"), 0u) << "a restarted source is not 'out of order'";
  p.stop_all();
}

TEST(Crashes, AKilledPredictionServiceLeavesTheEstimatorPublishingAndAnswersAgainAfterRestart) {
  Pipeline p(207, "crash-prediction");
  ASSERT_NO_FATAL_FAILURE(p.start());
  p.prediction->signal(SIGKILL);
  ASSERT_EQ(p.prediction->wait(5s), std::optional<int>(128 + SIGKILL));
  const std::size_t before = p.states();
  std::this_thread::sleep_for(1s);
  EXPECT_GT(p.states(), before + 80) << "the estimator keeps publishing at ~100 Hz without the prediction service";
  EXPECT_TRUE(p.estimator->running());
  EXPECT_TRUE(p.bridge->running());
  EXPECT_FALSE(p.observer.ask("synth01", {0.1}, 15, 300ms)) << "nobody answers while it is down";

  const auto restarted_at = std::chrono::steady_clock::now();
  p.prediction = p.launch.prediction({}, "prediction-2");
  ASSERT_TRUE(wait_until([&] { return ok_and_fresh(ask(p.observer)); }, 10s)) << p.prediction->log();
  const double ok_after = since(restarted_at);
  auto r = ask(p.observer);
  ASSERT_TRUE(r);
  EXPECT_LT(r->estimate_age_ns(), 250'000'000);
  std::printf("CRASH prediction: ok (locked, fresh) %.2f s after the restart\n", ok_after);
  RecordProperty("ok_after_restart_s", std::to_string(ok_after));
  EXPECT_LT(ok_after, 5.0);
  p.stop_all();
}

bool any_exists(const std::vector<std::string>& files) {
  return std::any_of(files.begin(), files.end(), [](const std::string& f) { return std::filesystem::exists(f); });
}

// Alone on its domain (Fast DDS 2.9 senders re-create a dead listener's port file; see
// docs/services.md) and on its own /dev/shm (any service starting in a parallel test would
// remove the killed process's files too, before this test looks). One TEST per service so
// each has its own domain.
void shm_kill_restart_clean_stop(int domain, const std::string& service) {
  const std::string why = use_private_dev_shm();
  if (!why.empty()) GTEST_SKIP() << "needs a private /dev/shm (root or CAP_SYS_ADMIN): " << why;
  Launcher launch(domain, "shm-" + service);
  const std::vector<std::string> shm{"--set", "dds.transports=udp+shm"};
  auto start = [&](const std::string& log) {
    if (service == "estimator") return launch.estimator(shm, log);
    if (service == "prediction") return launch.prediction(shm, log);
    std::vector<std::string> args = shm;
    args.insert(args.end(), {"--duration", "60"});
    return launch.bridge(args, log);
  };
  auto first = start(service + "-1");
  std::vector<std::string> files;
  ASSERT_TRUE(wait_until([&] { files = shm_files_of(first->pid()); return files.size() >= 3; }, 10s)) << first->log();
  first->signal(SIGKILL);
  ASSERT_EQ(first->wait(5s), std::optional<int>(128 + SIGKILL));
  ASSERT_TRUE(any_exists(files)) << "a killed Fast DDS process leaves its shared-memory files";

  // Starts a service over the leftovers `left` and waits until each is gone or the new process
  // uses it again (Fast DDS takes the lowest free port, so the new one may re-create a removed
  // port file a moment after its first files appear); returns the files the new one uses.
  auto restart_over = [&](const std::vector<std::string>& left, const std::string& log, std::unique_ptr<Process>& proc) {
    proc = start(log);
    std::vector<std::string> now_used, stale;
    const bool settled = wait_until(
        [&] {
          now_used = shm_files_of(proc->pid());
          stale.clear();
          for (const auto& f : left) {
            const bool reused = std::find(now_used.begin(), now_used.end(), f) != now_used.end();
            if (!reused && std::filesystem::exists(f)) stale.push_back(f);
          }
          return now_used.size() >= 3 && stale.empty();
        },
        10s);
    EXPECT_TRUE(settled) << "still there: " << (stale.empty() ? std::string("(none; the new process has < 3 files)") : stale.front())
                         << (stale.size() > 1 ? " and others" : "") << "\n" << proc->log();
    // The service logs the clean-up before its participant exists, but the line can reach the
    // log file after the new files appear (seen under ASan): wait for it.
    const bool said = wait_until([&] { return proc->log().find("stale Fast DDS shared-memory") != std::string::npos; }, 3s);
    EXPECT_TRUE(said) << proc->log();
    return now_used;
  };
  std::unique_ptr<Process> second;
  std::vector<std::string> now_used = restart_over(files, service + "-2", second);
  ASSERT_GE(now_used.size(), 3u) << second->log();
  second->signal(SIGTERM);
  const std::optional<int> exit_code = second->wait(15s);
  if (exit_code == std::optional<int>(71) && second->log().find("shutdown did not finish") != std::string::npos) {
    // Fast DDS 2.9 can block a participant's deletion after a peer on shared memory was killed
    // (once in three fresh-clone CI runs, under ctest -j2; never in 15 runs alone). The
    // service's watchdog then exits 71 without its clean-up, as designed: the leftovers must
    // go at the next start, and that start must stop cleanly.
    std::printf("CRASH %s: shutdown blocked inside Fast DDS after the restart (exit 71); checking the next start\n",
                service.c_str());
    testing::Test::RecordProperty("shutdown_blocked", "1");
    std::unique_ptr<Process> third;
    now_used = restart_over(now_used, service + "-3", third);
    third->signal(SIGTERM);
    EXPECT_EQ(third->wait(15s), std::optional<int>(0)) << third->log();
  } else {
    EXPECT_EQ(exit_code, std::optional<int>(0)) << second->log();
  }
  EXPECT_FALSE(any_exists(now_used)) << "a clean stop of the " << service << " deletes its /dev/shm files";
  EXPECT_FALSE(any_exists(files));
}

TEST(Crashes, SharedMemoryOfAKilledEstimatorIsCleanedAtRestartAndACleanStopLeavesNone) {
  shm_kill_restart_clean_stop(208, "estimator");
}

TEST(Crashes, SharedMemoryOfAKilledBridgeIsCleanedAtRestartAndACleanStopLeavesNone) {
  shm_kill_restart_clean_stop(209, "bridge");
}

TEST(Crashes, SharedMemoryOfAKilledPredictionServiceIsCleanedAtRestartAndACleanStopLeavesNone) {
  shm_kill_restart_clean_stop(204, "prediction");
}

}  // namespace
}  // namespace gaitcast::system_test

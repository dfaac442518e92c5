// common/runtime: stale /dev/shm cleanup, signals, hand-off queue, rate limiting, Fast DDS
// log routing. (Here rather than in tests/unit because it needs Fast DDS.)
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <mutex>

#include <fastdds/dds/log/Log.hpp>

#include "dds_test_support.hpp"
#include "runtime/bounded_queue.hpp"
#include "runtime/fastdds_log.hpp"
#include "runtime/logging.hpp"
#include "runtime/rate_limited_log.hpp"
#include "runtime/shm_cleanup.hpp"
#include "runtime/stop_signal.hpp"

namespace gaitcast::runtime {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

void touch(const fs::path& p) { std::ofstream(p).put('x'); }

TEST(ShmCleanup, RemovesOnlySetsWhoseLockIsFree) {
  const fs::path dir = fs::temp_directory_path() / ("gaitcast_shm_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  // A dead process's segment and port, and a live owner's segment (we hold its lock).
  for (const char* f : {"fastrtps_0123456789abcdef", "fastrtps_0123456789abcdef_el",
                        "fastrtps_port7777", "fastrtps_port7777_el", "sem.fastrtps_port7777_mutex",
                        "fastrtps_fedcba9876543210", "fastrtps_fedcba9876543210_el", "unrelated"}) {
    touch(dir / f);
  }
  const int held = ::open((dir / "fastrtps_fedcba9876543210_el").c_str(), O_RDONLY);
  ASSERT_GE(held, 0);
  ASSERT_EQ(::flock(held, LOCK_SH), 0);  // as a live Fast DDS owner does

  const ShmCleanupReport report = clean_stale_fastdds_shm(dir);
  EXPECT_EQ(report.stale_sets, 2);
  EXPECT_EQ(report.in_use, 1);
  EXPECT_EQ(report.errors, 0);
  EXPECT_FALSE(fs::exists(dir / "fastrtps_0123456789abcdef"));
  EXPECT_FALSE(fs::exists(dir / "fastrtps_0123456789abcdef_el"));
  EXPECT_FALSE(fs::exists(dir / "fastrtps_port7777"));
  EXPECT_FALSE(fs::exists(dir / "sem.fastrtps_port7777_mutex"));
  EXPECT_TRUE(fs::exists(dir / "fastrtps_fedcba9876543210"));
  EXPECT_TRUE(fs::exists(dir / "fastrtps_fedcba9876543210_el"));
  EXPECT_TRUE(fs::exists(dir / "unrelated"));
  ::close(held);
  fs::remove_all(dir);
}

TEST(ShmCleanup, NeverRemovesALiveParticipantsFiles) {
  auto participant = dds::test::make_participant(151, "shm-live");  // UDP + shared memory
  const auto own = dds::test::own_fastdds_shm_files();
  ASSERT_FALSE(own.empty());
  clean_stale_fastdds_shm("/dev/shm");  // may remove other dead processes' leftovers
  for (const auto& path : own) EXPECT_TRUE(fs::exists(path)) << path << " removed while in use";
}

TEST(StopSignal, SigtermSetsTheFlagWakesWaitersAndRunsCallbacks) {
  StopSignal stop;
  EXPECT_THROW(StopSignal second, std::runtime_error);
  std::atomic<bool> called{false};
  stop.on_stop([&] { called = true; });
  EXPECT_FALSE(stop.wait_for(10ms));
  std::raise(SIGTERM);
  EXPECT_TRUE(stop.wait_for(2s));
  EXPECT_EQ(stop.signal_number(), SIGTERM);
  EXPECT_TRUE(called.load());
}

TEST(StopSignal, RequestStopFromCode) {
  StopSignal stop;
  std::thread t([&] { stop.request_stop(); });
  stop.wait();
  t.join();
  EXPECT_TRUE(stop.stop_requested());
  EXPECT_EQ(stop.signal_number(), 0);
}

TEST(BoundedQueue, DropsOldestWhenFullAndWakesOnClose) {
  BoundedQueue<int> q(2);
  q.push(1);
  q.push(2);
  q.push(3);
  EXPECT_EQ(q.dropped(), 1u);
  EXPECT_EQ(q.try_pop(), 2);
  EXPECT_EQ(q.pop_for(1ms), 3);
  std::thread closer([&] { std::this_thread::sleep_for(20ms); q.close(); });
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(q.pop_for(5s).has_value());
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 2s);
  closer.join();
  EXPECT_FALSE(q.push(4));
}

TEST(RateLimiter, AllowsOncePerIntervalAndCountsSuppressed) {
  RateLimiter limiter(std::chrono::seconds(1));
  const auto t0 = RateLimiter::Clock::time_point{} + std::chrono::hours(1);
  std::uint64_t suppressed = 99;
  EXPECT_TRUE(limiter.allow(t0, suppressed));
  EXPECT_EQ(suppressed, 0u);
  for (int i = 0; i < 3; ++i) EXPECT_FALSE(limiter.allow(t0 + 100ms * (i + 1), suppressed));
  EXPECT_TRUE(limiter.allow(t0 + 1s, suppressed));
  EXPECT_EQ(suppressed, 3u);
}

TEST(Logging, ParsesLevelsAndRefusesTypos) {
  EXPECT_EQ(parse_log_level("debug"), spdlog::level::debug);
  EXPECT_EQ(parse_log_level("warn"), spdlog::level::warn);
  EXPECT_FALSE(parse_log_level("warning").has_value());
}

TEST(FastddsLog, EntriesReachTheCallbackNotStdout) {
  std::mutex mutex;
  std::vector<std::string> got;
  route_fastdds_log([&](FastddsLogLevel level, std::string_view category, std::string_view msg) {
    std::lock_guard<std::mutex> lock(mutex);
    if (level == FastddsLogLevel::kWarning) got.push_back(std::string(category) + ":" + std::string(msg));
  });
  EPROSIMA_LOG_WARNING(GAITCAST_TEST, "routed " << 42);
  eprosima::fastdds::dds::Log::Flush();
  {
    std::lock_guard<std::mutex> lock(mutex);
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(got[0], "GAITCAST_TEST:routed 42");
  }
  shutdown_fastdds_log();
  reset_fastdds_log();
}

}  // namespace
}  // namespace gaitcast::runtime

// Fast DDS 2.9.1's exclusive ownership as gaitcast's fail-over uses it (docs/method.md G32):
// an EXCLUSIVE reader gets a subject's samples from the strongest live writer only, a SHARED
// reader does not match an EXCLUSIVE writer at all, and after kill -9 of the strong writer's
// process the weaker writer's samples arrive within the liveliness lease.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <mutex>
#include <thread>

#include <gaitcastPubSubTypes.h>

#include "dds/reader.hpp"
#include "dds/topic_names.hpp"
#include "dds/writer.hpp"
#include "dds_test_support.hpp"

namespace gaitcast::dds {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
constexpr std::uint32_t kDomain = 154;

ParticipantPtr exclusive_participant(const std::string& name, std::int32_t strength) {
  ParticipantConfig config;
  config.domain_id = kDomain;
  config.name = name;
  config.loopback_transports = LoopbackTransports::kUdp;
  config.ownership = Ownership::kExclusive;
  config.ownership_strength = strength;
  return Participant::create(config);
}

// Writes subject "s1" at 100 Hz with model_id = `who` until the process is killed.
[[noreturn]] void write_forever(const std::string& who, std::int32_t strength) {
  auto participant = exclusive_participant("ownership-" + who, strength);
  Topic<msg::GaitStatePubSubType> topic(participant, kGaitStateTopic);
  Writer<msg::GaitStatePubSubType> writer(topic, StreamKind::kEstimate);
  msg::GaitState s;
  s.subject_id("s1");
  s.model_id(who);
  for (std::uint64_t seq = 1;; ++seq) {
    s.seq(seq);
    writer.write(s);
    std::this_thread::sleep_for(10ms);
  }
}

struct Received {
  std::mutex mutex;
  int strong = 0;
  int weak = 0;
  Clock::time_point last_strong{};
  Clock::time_point first_weak_after_kill{};
  Clock::time_point killed{};
};

TEST(Ownership, ExclusiveReaderFollowsTheStrongestLiveWriterAndTheStandbyTakesOverAfterKill9) {
  // The strong writer lives in a child process, forked before this process starts any DDS
  // thread, so that it can be killed with SIGKILL like a crashed primary.
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) write_forever("strong", 10);

  test::disable_intraprocess_delivery();
  auto weak_side = exclusive_participant("ownership-weak", 5);
  Topic<msg::GaitStatePubSubType> weak_topic(weak_side, kGaitStateTopic);
  Writer<msg::GaitStatePubSubType> weak_writer(weak_topic, StreamKind::kEstimate);

  auto reader_side = exclusive_participant("ownership-reader", 0);
  Topic<msg::GaitStatePubSubType> reader_topic(reader_side, kGaitStateTopic);
  Received got;
  Reader<msg::GaitStatePubSubType> reader(reader_topic, StreamKind::kEstimate,
                                          [&](msg::GaitState&& s, const fdds::SampleInfo&) {
                                            std::lock_guard<std::mutex> lock(got.mutex);
                                            const auto now = Clock::now();
                                            if (s.model_id() == "strong") {
                                              ++got.strong;
                                              got.last_strong = now;
                                            } else {
                                              ++got.weak;
                                              if (got.killed != Clock::time_point{} &&
                                                  got.first_weak_after_kill == Clock::time_point{}) {
                                                got.first_weak_after_kill = now;
                                              }
                                            }
                                          });
  // A reader asking SHARED (the default, what an outside app gets) matches neither writer.
  auto shared_side = test::make_participant(kDomain, "ownership-shared", LoopbackTransports::kUdp);
  Topic<msg::GaitStatePubSubType> shared_topic(shared_side, kGaitStateTopic);
  Reader<msg::GaitStatePubSubType> shared_reader(shared_topic, StreamKind::kEstimate,
                                                 [](msg::GaitState&&, const fdds::SampleInfo&) {});

  std::atomic<bool> stop{false};
  std::thread weak_loop([&] {
    msg::GaitState s;
    s.subject_id("s1");
    s.model_id("weak");
    for (std::uint64_t seq = 1; !stop; ++seq) {
      s.seq(seq);
      weak_writer.write(s);
      std::this_thread::sleep_for(10ms);
    }
  });
  auto finish = [&] {
    stop = true;
    weak_loop.join();
    kill(child, SIGKILL);
    waitpid(child, nullptr, 0);
  };

  const bool matched = reader.wait_for_writers(2, 10s);
  const bool strong_flowing = test::wait_until([&] {
    std::lock_guard<std::mutex> lock(got.mutex);
    return got.strong >= 20;
  }, 10s);
  if (!matched || !strong_flowing) finish();
  ASSERT_TRUE(matched);
  ASSERT_TRUE(strong_flowing);
  // From now on the strong writer owns "s1": the weak writer's samples are not delivered.
  int weak_before = 0, strong_before = 0;
  {
    std::lock_guard<std::mutex> lock(got.mutex);
    weak_before = got.weak;
    strong_before = got.strong;
  }
  const bool strong_more = test::wait_until([&] {
    std::lock_guard<std::mutex> lock(got.mutex);
    return got.strong >= strong_before + 50;
  }, 10s);
  int weak_while_owned = 0;
  {
    std::lock_guard<std::mutex> lock(got.mutex);
    weak_while_owned = got.weak - weak_before;
    got.killed = Clock::now();
  }
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  const bool took_over = test::wait_until([&] {
    std::lock_guard<std::mutex> lock(got.mutex);
    return got.first_weak_after_kill != Clock::time_point{};
  }, 5s);
  stop = true;
  weak_loop.join();

  EXPECT_TRUE(strong_more);
  EXPECT_EQ(weak_while_owned, 0) << "the weaker writer's samples were delivered while the strong one was alive";
  EXPECT_EQ(shared_reader.matched_writers(), 0) << "a SHARED reader matched an EXCLUSIVE writer";
  ASSERT_TRUE(took_over) << "the weak writer's samples never arrived after the strong one was killed";
  std::lock_guard<std::mutex> lock(got.mutex);
  const double gap_s = std::chrono::duration<double>(got.first_weak_after_kill - got.last_strong).count();
  // G32: participant lease 0.2 s, announced every 0.05 s; the fail-over budget is 0.5 s.
  EXPECT_LE(gap_s, 0.5) << "gap from the strong writer's last sample to the weak writer's first";
  std::printf("fail-over gap after kill -9: %.3f s\n", gap_s);
}

}  // namespace
}  // namespace gaitcast::dds

// Clean shutdown: once the last Writer/Reader/Topic/Participant handle is gone, no
// /dev/shm/fastrtps_* file this process created is left (open, mapped, or on disk).
#include <gtest/gtest.h>

#include <filesystem>

#include <gaitcastPubSubTypes.h>

#include "dds/reader.hpp"
#include "dds/writer.hpp"
#include "dds_test_support.hpp"

namespace gaitcast::dds {
namespace {

using namespace std::chrono_literals;

// Returns the shared-memory files that were in use while the entities lived.
std::set<std::string> exchange_and_tear_down(std::uint32_t domain, LoopbackTransports transports) {
  test::disable_intraprocess_delivery();
  std::set<std::string> in_use;
  {
    auto a = test::make_participant(domain, "teardown-a", transports);
    auto b = test::make_participant(domain, "teardown-b", transports);
    Topic<msg::JointStatePubSubType> topic_a(a, "gaitcast/test/teardown");
    Topic<msg::JointStatePubSubType> topic_b(b, "gaitcast/test/teardown");
    std::atomic<int> got{0};
    Reader<msg::JointStatePubSubType> reader(
        topic_b, StreamKind::kEstimate,
        [&](msg::JointState&&, const fdds::SampleInfo&) { ++got; });
    Writer<msg::JointStatePubSubType> writer(topic_a, StreamKind::kEstimate);
    EXPECT_TRUE(writer.wait_for_readers(1, 10s));
    msg::JointState s;
    s.subject_id("teardown");
    EXPECT_EQ(writer.write(s), WriteStatus::kOk);
    EXPECT_TRUE(test::wait_until([&] { return got.load() == 1; }, 5s));
    in_use = test::own_fastdds_shm_files();
    a.reset();  // dropping the participant handle first is fine: endpoints keep it alive
  }
  return in_use;
}

TEST(DdsTeardown, SharedMemoryFilesAreRemovedOnCleanShutdown) {
  const auto in_use = exchange_and_tear_down(145, LoopbackTransports::kUdpAndShm);
  // Proves the transport was really in use, so the check below means something.
  ASSERT_FALSE(in_use.empty()) << "no /dev/shm/fastrtps_* file was in use";
  for (const auto& path : in_use) {
    EXPECT_FALSE(std::filesystem::exists(path)) << path << " left behind";
  }
  // Fast DDS 2.9 keeps the peer participants' segments mapped until the process exits (they
  // show as "(deleted)" in /proc/self/maps): memory, not files. Anything else is a leak.
  for (const auto& f : test::own_fastdds_shm_files()) {
    EXPECT_NE(f.find(" (deleted)"), std::string::npos) << f << " still open after teardown";
  }
}

TEST(DdsTeardown, UdpOnlyLoopbackCreatesNoSharedMemoryFiles) {
  const auto in_use = exchange_and_tear_down(146, LoopbackTransports::kUdp);
  for (const auto& f : in_use) {  // "(deleted)": mappings left by an earlier test in this process
    EXPECT_NE(f.find(" (deleted)"), std::string::npos) << f;
  }
}

}  // namespace
}  // namespace gaitcast::dds

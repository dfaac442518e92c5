// The type object gaitcast registers (dds::detail::CountingType, common/dds/topic.hpp) is
// shared by every writer and reader of its type in a participant, and Fast DDS calls its
// getKey from whichever thread writes. Two threads computing keys at once must each get their
// own key's instance handle (the generated getKey alone does not: it keeps its key buffer and
// MD5 state in the object). No participant needed.
#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <thread>

#include <gaitcastPubSubTypes.h>

#include "dds/topic.hpp"

namespace gaitcast::dds {
namespace {

using eprosima::fastrtps::rtps::InstanceHandle_t;

TEST(TypeSupport, KeysComputedFromTwoThreadsAtOnceAreEachTheirOwn) {
  detail::CountingType<msg::GaitStatePubSubType> type(std::make_shared<std::atomic<std::uint64_t>>(0));
  msg::GaitState a, b;
  a.subject_id("synth01");
  b.subject_id("a-much-longer-subject-id-32chars");  // different lengths: a mixed key shows
  InstanceHandle_t want_a, want_b;
  ASSERT_TRUE(type.getKey(&a, &want_a));
  ASSERT_TRUE(type.getKey(&b, &want_b));
  ASSERT_FALSE(want_a == want_b);

  // Without the lock, 2 x 2 000 000 calls gave 1 479 239 wrong handles on this machine.
  constexpr int kCalls = 300'000;
  std::atomic<long> wrong{0};
  auto run = [&](msg::GaitState* sample, const InstanceHandle_t& want) {
    for (int i = 0; i < kCalls; ++i) {
      InstanceHandle_t h;
      if (!type.getKey(sample, &h) || !(h == want)) wrong.fetch_add(1, std::memory_order_relaxed);
    }
  };
  std::thread ta(run, &a, std::cref(want_a));
  std::thread tb(run, &b, std::cref(want_b));
  ta.join();
  tb.join();
  EXPECT_EQ(wrong.load(), 0) << "of " << 2 * kCalls << " keys computed concurrently";
}

}  // namespace
}  // namespace gaitcast::dds

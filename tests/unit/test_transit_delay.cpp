// G34: a state's time queued on the way, measured without synchronised clocks
// (services/prediction/transit_delay.hpp).
#include <gtest/gtest.h>

#include "prediction/transit_delay.hpp"

namespace gaitcast::prediction {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kOtherHost = 3LL * 86'400'000 * kMs;  // the writer's clock, days apart

TEST(TransitDelay, UsualTransitOnAnotherClockIsNoExcess) {
  TransitDelay t;
  for (int i = 0; i < 100; ++i) {
    const std::int64_t publish = i * 10 * kMs;
    EXPECT_EQ(t.excess(publish, publish + kOtherHost + kMs), 0) << i;
  }
}

TEST(TransitDelay, TimeQueuedOnTheWayIsTheExcess) {
  TransitDelay t;
  std::int64_t publish = 0;
  for (; publish < 1000 * kMs; publish += 10 * kMs) t.excess(publish, publish + kOtherHost + kMs);
  EXPECT_EQ(t.excess(publish, publish + kOtherHost + kMs + 600 * kMs), 600 * kMs);
}

TEST(TransitDelay, ADelayedFirstSampleDoesNotBecomeTheBaseline) {
  TransitDelay t;
  EXPECT_EQ(t.excess(0, kOtherHost + 600 * kMs), 0);  // nothing to compare with yet
  EXPECT_EQ(t.excess(10 * kMs, 10 * kMs + kOtherHost + kMs), 0);
  EXPECT_EQ(t.excess(20 * kMs, 20 * kMs + kOtherHost + 600 * kMs), 599 * kMs);
}

TEST(TransitDelay, ALongerRouteIsTheBaselineWithinTwoWindows) {
  const std::int64_t window = 1000 * kMs;
  TransitDelay t(window);
  std::int64_t publish = 0;
  for (; publish < 3 * window; publish += 10 * kMs) t.excess(publish, publish + kMs);
  // From now on every sample takes 50 ms longer (another route, or the clocks drifted apart).
  const std::int64_t changed = publish;
  std::int64_t last = 0;
  for (; publish < changed + 2 * window + 10 * kMs; publish += 10 * kMs) last = t.excess(publish, publish + 51 * kMs);
  EXPECT_EQ(last, 0);
}

TEST(TransitDelay, ASampleDelayedAsANewWindowBeginsIsJudgedByThePreviousOne) {
  const std::int64_t window = 1000 * kMs;
  TransitDelay t(window);
  std::int64_t publish = 0;
  for (; publish < window; publish += 10 * kMs) t.excess(publish, publish + kMs);
  // Received exactly one window after the first: it starts the next window, queued 600 ms.
  EXPECT_EQ(t.excess(publish - 600 * kMs, publish + kMs), 600 * kMs);
}

TEST(TransitDelay, ResetForgetsTheOldWritersClock) {
  TransitDelay t;
  t.excess(0, kOtherHost + kMs);
  t.reset();  // a restarted estimator on a host whose clock is 2 s behind
  EXPECT_EQ(t.excess(0, kOtherHost + 2000 * kMs + kMs), 0);
  EXPECT_EQ(t.excess(10 * kMs, 10 * kMs + kOtherHost + 2000 * kMs + kMs), 0);
}

}  // namespace
}  // namespace gaitcast::prediction

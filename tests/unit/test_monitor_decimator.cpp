#include "runtime/monitor_decimator.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace gaitcast::runtime {
namespace {

int count_due(MonitorDecimator& d, std::int64_t from_ns, int samples, std::int64_t step_ns, std::int64_t jitter_ns) {
  int n = 0;
  for (int i = 0; i < samples; ++i) {
    const std::int64_t jitter = (i % 2 == 0) ? jitter_ns : -jitter_ns;
    n += d.due(from_ns + i * step_ns + jitter) ? 1 : 0;
  }
  return n;
}

TEST(MonitorDecimator, HundredHertzWithJitterGivesTwentyHertz) {
  MonitorDecimator d(20.0);
  // 10 s of 100 Hz stamps, +-1 ms jitter: every 5th sample, 200 in all.
  EXPECT_EQ(count_due(d, 1'000'000'000, 1000, 10'000'000, 1'000'000), 200);
}

TEST(MonitorDecimator, FirstSampleAndARestartedSourceAreDue) {
  MonitorDecimator d(20.0);
  EXPECT_TRUE(d.due(5'000'000'000));
  EXPECT_FALSE(d.due(5'010'000'000));
  EXPECT_TRUE(d.due(1'000'000));  // the stamps went back: a restarted bridge
  EXPECT_FALSE(d.due(11'000'000));
  EXPECT_TRUE(d.due(51'000'000));
}

TEST(MonitorDecimator, SlowerSourcesPassWholeAndZeroIsOff) {
  MonitorDecimator slow(20.0);
  EXPECT_EQ(count_due(slow, 0, 100, 100'000'000, 0), 100);  // 10 Hz in: every sample
  MonitorDecimator off(0.0);
  EXPECT_EQ(count_due(off, 0, 100, 10'000'000, 0), 0);
}

}  // namespace
}  // namespace gaitcast::runtime

#pragma once
/// @file clock.hpp
/// @brief The two clocks of the IDL: CLOCK_MONOTONIC ("mono") and CLOCK_REALTIME ("wall"), ns.

#include <cstdint>
#include <ctime>

namespace gaitcast::runtime {

inline std::int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

inline std::int64_t wall_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

/// Sleeps until the CLOCK_MONOTONIC instant `deadline_ns` (absolute, so periods do not drift).
inline void sleep_until_mono_ns(std::int64_t deadline_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline_ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(deadline_ns % 1'000'000'000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
  }
}

}  // namespace gaitcast::runtime

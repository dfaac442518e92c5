#pragma once
/// @file monitor_decimator.hpp
/// Which of a subject's samples also go to its monitor topic (docs/method.md G55): viewers such
/// as gaitcast-dashboard read a decimated copy, so the 100 Hz topics the controllers depend on
/// have no extra reader to send to.

#include <cstdint>
#include <limits>

namespace gaitcast::runtime {

class MonitorDecimator {
 public:
  /// rate_hz <= 0: never due (the monitor topic is off).
  explicit MonitorDecimator(double rate_hz)
      : period_ns_(rate_hz > 0.0 ? static_cast<std::int64_t>(1e9 / rate_hz) : 0) {}

  /// True for the first sample, then once per period by the samples' own stamps. A sample up to
  /// 10 % early counts as on time, so 100 Hz stamps with jitter give every 5th at 20 Hz, not
  /// every 6th. A stamp that goes back (a restarted source) starts again.
  bool due(std::int64_t stamp_ns) {
    if (period_ns_ == 0) return false;
    if (last_ns_ != kNever && stamp_ns >= last_ns_ && stamp_ns - last_ns_ < period_ns_ - period_ns_ / 10) {
      return false;
    }
    last_ns_ = stamp_ns;
    return true;
  }

 private:
  static constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::min();
  std::int64_t period_ns_;
  std::int64_t last_ns_ = kNever;
};

}  // namespace gaitcast::runtime

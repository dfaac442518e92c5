#pragma once
/// @file step_budget.hpp
/// @brief The most MHE steps per second the whole estimator service starts (G31, item 5 of
/// docs/method.md): beyond what this host's DDS pipeline carries, more published states are
/// not more delivered ones (measured: docs/services.md "Overload"). A worker books the next
/// start instant before each turn and waits for it; the round robin then decimates every
/// subject evenly to the budget. Thread-safe.

#include <algorithm>
#include <cstdint>
#include <mutex>

namespace gaitcast::estimator {

class StepBudget {
 public:
  /// `steps_per_s` <= 0: unlimited. `burst_s`: how far a quiet spell lets steps start back to
  /// back (a burst of simultaneous arrivals is not spread out below the budget).
  explicit StepBudget(double steps_per_s, double burst_s = 0.01)
      : interval_ns_(steps_per_s > 0 ? static_cast<std::int64_t>(1e9 / steps_per_s) : 0),
        burst_ns_(static_cast<std::int64_t>(burst_s * 1e9)) {}

  bool unlimited() const { return interval_ns_ == 0; }
  /// Books the next step: the instant (>= now is a wait, earlier is "start now") it may start.
  std::int64_t book(std::int64_t now_ns) {
    if (interval_ns_ == 0) return now_ns;
    std::lock_guard<std::mutex> lock(mutex_);
    const std::int64_t start = std::max(next_ns_, now_ns - burst_ns_);
    next_ns_ = start + interval_ns_;
    return start;
  }

 private:
  const std::int64_t interval_ns_, burst_ns_;
  std::mutex mutex_;
  std::int64_t next_ns_ = INT64_MIN / 2;
};

}  // namespace gaitcast::estimator

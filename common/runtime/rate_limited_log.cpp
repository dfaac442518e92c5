#include "runtime/rate_limited_log.hpp"

namespace gaitcast::runtime {

bool RateLimiter::allow(Clock::time_point now, std::uint64_t& suppressed) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (emitted_ && now - last_ < interval_) {
    ++suppressed_;
    return false;
  }
  emitted_ = true;
  last_ = now;
  suppressed = suppressed_;
  suppressed_ = 0;
  return true;
}

}  // namespace gaitcast::runtime

#pragma once
/// @file rate_limited_log.hpp
/// @brief Logs a recurring warning at most once per interval, with the number suppressed.
///
///   runtime::RateLimitedLog bad_sample_log(std::chrono::seconds(5));
///   bad_sample_log.warn(*logger, "subject {}: NaN velocity rejected", id);
///   // -> "subject s1: NaN velocity rejected (+41 similar suppressed)"
///
/// One object per kind of message (per call site). Thread-safe.

#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

#include <spdlog/spdlog.h>

namespace gaitcast::runtime {

class RateLimiter {
 public:
  using Clock = std::chrono::steady_clock;
  explicit RateLimiter(Clock::duration interval) : interval_(interval) {}

  /// True when a message may be emitted now; then `suppressed` holds how many were refused
  /// since the last allowed one.
  bool allow(Clock::time_point now, std::uint64_t& suppressed);

 private:
  Clock::duration interval_;
  std::mutex mutex_;
  bool emitted_ = false;
  Clock::time_point last_{};
  std::uint64_t suppressed_ = 0;
};

class RateLimitedLog {
 public:
  explicit RateLimitedLog(RateLimiter::Clock::duration interval) : limiter_(interval) {}

  template <class... Args>
  void log(spdlog::logger& logger, spdlog::level::level_enum level,
           spdlog::format_string_t<Args...> format, Args&&... args) {
    if (!logger.should_log(level)) return;
    std::uint64_t suppressed = 0;
    if (!limiter_.allow(RateLimiter::Clock::now(), suppressed)) return;
    std::string text = fmt::format(format, std::forward<Args>(args)...);
    if (suppressed > 0) text += fmt::format(" (+{} similar suppressed)", suppressed);
    logger.log(level, "{}", text);
  }

  template <class... Args>
  void warn(spdlog::logger& logger, spdlog::format_string_t<Args...> format, Args&&... args) {
    log(logger, spdlog::level::warn, format, std::forward<Args>(args)...);
  }

 private:
  RateLimiter limiter_;
};

}  // namespace gaitcast::runtime

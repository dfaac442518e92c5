#pragma once
/// @file stall_watchdog.hpp
/// @brief Detects a processing thread stuck inside one item, so the service can exit and be
/// restarted by its supervisor instead of silently serving nothing.
///
/// Why: Fast DDS 2.9.1 can deadlock a DataWriter when a remote reader is removed while the
/// flow controller is re-sending to it (lock-order inversion between
/// StatefulWriter::matched_reader_remove and the flow controller thread; fixed upstream after
/// 2.9, see docs/services.md). The writing thread then blocks forever inside write().
/// Each processing thread marks begin()/end() around one item; check() from another thread
/// reports a thread busy for longer than the timeout. Lock-free, no allocation.

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

namespace gaitcast::runtime {

class StallWatchdog {
 public:
  static constexpr int kMaxThreads = 64;

  StallWatchdog() = default;
  ~StallWatchdog() { stop_monitor(); }
  StallWatchdog(const StallWatchdog&) = delete;
  StallWatchdog& operator=(const StallWatchdog&) = delete;

  /// Starts a thread (no DDS calls, so it cannot block on Fast DDS's locks) that checks every
  /// 0.5 s and calls exit_stalled() for a thread stuck longer than timeout_s. `service` names
  /// the service in the message.
  void start_monitor(double timeout_s, std::string service);
  void stop_monitor();

  /// Thread `slot` (0..kMaxThreads-1, one per thread) starts an item at mono_ns.
  void begin(int slot, std::int64_t now_ns) { busy_since_[static_cast<std::size_t>(slot)].store(now_ns, std::memory_order_relaxed); }
  void end(int slot) { busy_since_[static_cast<std::size_t>(slot)].store(0, std::memory_order_relaxed); }
  /// The slot of a thread busy with one item for longer than `timeout_ns`, or -1.
  int stalled(std::int64_t now_ns, std::int64_t timeout_ns) const {
    for (int i = 0; i < kMaxThreads; ++i) {
      const std::int64_t since = busy_since_[static_cast<std::size_t>(i)].load(std::memory_order_relaxed);
      if (since != 0 && now_ns - since > timeout_ns) return i;
    }
    return -1;
  }

 private:
  std::array<std::atomic<std::int64_t>, kMaxThreads> busy_since_{};
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::thread monitor_;
};

/// Logs `what` as critical, flushes the logs and ends the process with exit code 70
/// (EX_SOFTWARE) without running destructors (they would block on the same lock).
[[noreturn]] void exit_stalled(const std::string& what);

/// From a stop request on, `_exit`s the process with code 71 if the shutdown has not finished
/// within `timeout_s` (a DDS entity deletion blocked by the same Fast DDS bug).
void arm_shutdown_watchdog(double timeout_s);

}  // namespace gaitcast::runtime

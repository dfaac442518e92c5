#include "runtime/stall_watchdog.hpp"

#include <unistd.h>

#include <chrono>
#include <ctime>
#include <thread>

#include <spdlog/spdlog.h>

namespace gaitcast::runtime {

void exit_stalled(const std::string& what) {
  if (auto log = spdlog::default_logger()) {
    log->critical("{}; exiting (code 70) so a supervisor can restart the service", what);
    log->flush();
  }
  _exit(70);
}

void StallWatchdog::start_monitor(double timeout_s, std::string service) {
  const auto timeout_ns = static_cast<std::int64_t>(timeout_s * 1e9);
  monitor_ = std::thread([this, timeout_ns, service = std::move(service)] {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!wake_.wait_for(lock, std::chrono::milliseconds(500), [this] { return stopping_; })) {
      timespec ts{};
      clock_gettime(CLOCK_MONOTONIC, &ts);
      const std::int64_t now = static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
      const int slot = stalled(now, timeout_ns);
      if (slot >= 0) {
        exit_stalled(service + ": processing thread " + std::to_string(slot) + " stuck in one item for more than " +
                     std::to_string(static_cast<double>(timeout_ns) * 1e-9) + " s");
      }
    }
  });
}

void StallWatchdog::stop_monitor() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (monitor_.joinable()) monitor_.join();
}

void arm_shutdown_watchdog(double timeout_s) {
  std::thread([timeout_s] {
    std::this_thread::sleep_for(std::chrono::duration<double>(timeout_s));
    if (auto log = spdlog::default_logger()) {
      log->critical("shutdown did not finish within {} s (blocked inside Fast DDS?); exiting (code 71)", timeout_s);
      log->flush();
    }
    _exit(71);
  }).detach();
}

}  // namespace gaitcast::runtime

#pragma once
// Host stall probe of gaitcast-soak-client (soak_client.cpp's file comment says why): one
// SCHED_FIFO 99 thread per CPU records every 1 ms wake-up later than a threshold, and the
// stalled time inside an interval is what excuses a late state.
#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

#include "runtime/clock.hpp"

namespace gaitcast::soak {

struct Interval {
  std::int64_t begin = 0, end = 0;  // CLOCK_MONOTONIC ns
};

// Host stalls seen by SCHED_FIFO 99 threads, one pinned to each CPU (see the file comment of
// soak_client.cpp).
class StallProbe {
 public:
  StallProbe(std::int64_t threshold_ns, bool enabled) : threshold_ns_(threshold_ns) {
    cpus_ = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    if (!enabled) return;
    for (int cpu = 0; cpu < cpus_; ++cpu) threads_.emplace_back([this, cpu] { run(static_cast<unsigned>(cpu)); });
  }
  ~StallProbe() { stop(); }
  void stop() {
    stop_ = true;
    for (auto& t : threads_) t.join();
    threads_.clear();
  }
  /// Threads that got SCHED_FIFO 99 and their CPU (needs root); with fewer than cpus(), a
  /// late wake-up could be guest load and nothing is excused.
  int realtime_threads() const { return realtime_threads_; }
  int cpus() const { return cpus_; }
  std::vector<Interval> stalls() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return stalls_;
  }
  std::int64_t worst_ns() const { return worst_ns_; }

 private:
  void run(unsigned cpu) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    sched_param param{};
    param.sched_priority = 99;
    const bool pinned = pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
    const bool fifo = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param) == 0;
    if (pinned && fifo) ++realtime_threads_;
    const timespec one_ms{0, 1'000'000};
    while (!stop_) {
      const std::int64_t before = runtime::mono_ns();
      nanosleep(&one_ms, nullptr);
      const std::int64_t after = runtime::mono_ns();
      const std::int64_t late = after - before - 1'000'000;
      if (late > threshold_ns_) {
        std::lock_guard<std::mutex> lock(mutex_);
        stalls_.push_back({before + 1'000'000, after});
        worst_ns_ = std::max(worst_ns_, late);
      }
    }
  }

  const std::int64_t threshold_ns_;
  std::atomic<bool> stop_{false};
  int cpus_ = 1;
  std::atomic<int> realtime_threads_{0};
  mutable std::mutex mutex_;
  std::vector<Interval> stalls_;
  std::int64_t worst_ns_ = 0;
  std::vector<std::thread> threads_;
};

// Stalled time inside [iv.begin, iv.end] (stalls may overlap each other: merged first).
inline std::int64_t stalled_within(const Interval& iv, const std::vector<Interval>& merged) {
  std::int64_t total = 0;
  for (const auto& st : merged) {
    const std::int64_t b = std::max(iv.begin, st.begin), e = std::min(iv.end, st.end);
    if (e > b) total += e - b;
  }
  return total;
}

inline std::vector<Interval> merge(std::vector<Interval> v) {
  std::sort(v.begin(), v.end(), [](const Interval& a, const Interval& b) { return a.begin < b.begin; });
  std::vector<Interval> out;
  for (const auto& iv : v) {
    if (!out.empty() && iv.begin <= out.back().end) {
      out.back().end = std::max(out.back().end, iv.end);
    } else {
      out.push_back(iv);
    }
  }
  return out;
}

}  // namespace gaitcast::soak

#pragma once
/// @file latency_stats.hpp
/// @brief p50/p99/max of latencies since the last status sample; thread-safe, no allocation
/// after construction (past `capacity` samples per period only the max is tracked).

#include <cstdint>
#include <mutex>
#include <vector>

namespace gaitcast::runtime {

class LatencyStats {
 public:
  struct Summary {
    std::uint64_t samples = 0;
    std::int64_t p50_ns = 0, p99_ns = 0, max_ns = 0;
  };

  explicit LatencyStats(std::size_t capacity = 1 << 15);
  void add(std::int64_t ns);
  /// The summary of everything added since the previous take(), and a reset.
  Summary take();

 private:
  std::mutex mutex_;
  std::vector<std::int64_t> values_, sorted_;
  std::size_t count_ = 0;
  std::uint64_t total_ = 0;
  std::int64_t max_ = 0;
};

}  // namespace gaitcast::runtime

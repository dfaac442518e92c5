#include "runtime/latency_stats.hpp"

#include <algorithm>

namespace gaitcast::runtime {


LatencyStats::LatencyStats(std::size_t capacity) : values_(capacity), sorted_(capacity) {}

void LatencyStats::add(std::int64_t ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++total_;
  max_ = std::max(max_, ns);
  if (count_ < values_.size()) values_[count_++] = ns;
}

LatencyStats::Summary LatencyStats::take() {
  std::size_t n = 0;
  Summary s;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    n = count_;
    std::copy(values_.begin(), values_.begin() + static_cast<std::ptrdiff_t>(n), sorted_.begin());
    s.samples = total_;
    s.max_ns = max_;
    count_ = 0;
    total_ = 0;
    max_ = 0;
  }
  if (n == 0) return s;
  auto begin = sorted_.begin(), end = sorted_.begin() + static_cast<std::ptrdiff_t>(n);
  auto at = [&](double q) {
    auto it = begin + static_cast<std::ptrdiff_t>(q * static_cast<double>(n - 1));
    std::nth_element(begin, it, end);
    return *it;
  };
  s.p50_ns = at(0.5);
  s.p99_ns = at(0.99);
  return s;
}

}  // namespace gaitcast::runtime

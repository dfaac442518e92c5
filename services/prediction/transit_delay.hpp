#pragma once
/// @file transit_delay.hpp
/// @brief G34 (docs/method.md): how much longer than usual a state took from its writer to this
/// service, without synchronised clocks.

#include <algorithm>
#include <cstdint>

namespace gaitcast::prediction {

/// receipt (this host's clock) − publish (the writer's clock) is the clocks' offset plus the
/// transit time; its smallest value over the last one to two windows stands for offset plus the
/// usual transit, so the excess over it is time the sample spent queued on the way (G34).
class TransitDelay {
 public:
  /// `window_ns`: the minimum is forgotten after one to two windows, so clock drift and a
  /// changed route are followed within that time.
  explicit TransitDelay(std::int64_t window_ns = 10'000'000'000) : window_ns_(window_ns) {}

  /// Excess transit (>= 0) of a sample written at `publish_ns` and received at `receipt_ns`.
  std::int64_t excess(std::int64_t publish_ns, std::int64_t receipt_ns) {
    const std::int64_t d = receipt_ns - publish_ns;
    if (!started_ || receipt_ns - bucket_start_ >= 2 * window_ns_) {
      previous_min_ = current_min_ = d;
      bucket_start_ = receipt_ns;
      started_ = true;
    } else if (receipt_ns - bucket_start_ >= window_ns_) {
      previous_min_ = current_min_;
      current_min_ = d;
      bucket_start_ = receipt_ns;
    }
    current_min_ = std::min(current_min_, d);
    return d - std::min(current_min_, previous_min_);
  }

  /// Another writer (a restarted or moved estimator): its clock may differ.
  void reset() { started_ = false; }

 private:
  std::int64_t window_ns_;
  bool started_ = false;
  std::int64_t bucket_start_ = 0, current_min_ = 0, previous_min_ = 0;
};

}  // namespace gaitcast::prediction

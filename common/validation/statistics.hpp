#pragma once
/// @file statistics.hpp
/// @brief Small, mergeable statistics used by the validation (paper §V): running moments for
/// Table III, sample quantiles for the Fig. 6 box plots, and interval-coverage counters.

#include <cmath>
#include <cstdint>
#include <vector>

namespace gaitcast::validation {

/// Count, mean and standard deviation, accumulated one value at a time and mergeable across
/// threads (Welford's update, Chan et al.'s pairwise merge: no catastrophic cancellation when
/// the mean is far from zero, unlike sum / sum-of-squares).
class Moments {
 public:
  void add(double x);
  void merge(const Moments& other);
  std::int64_t n() const { return n_; }
  /// NaN when empty.
  double mean() const;
  /// Sample standard deviation (n - 1 in the denominator); 0 for a single value, NaN when empty.
  double std() const;

 private:
  std::int64_t n_ = 0;
  double mean_ = 0.0, m2_ = 0.0;
};

/// Sample quantile p in [0, 1] of `sorted` (ascending), linear interpolation between order
/// statistics (Hyndman & Fan type 7: numpy's and matplotlib's default, so the figures and the
/// tables agree). NaN when empty.
double quantile_sorted(const std::vector<double>& sorted, double p);

/// Fraction of predictions whose measured value lies inside the predicted 95 % interval,
/// |predicted - measured| <= 1.96 sigma (calibration of the reported uncertainty).
struct Coverage {
  static constexpr double kZ95 = 1.959963984540054;
  std::int64_t n = 0, inside = 0;
  void add(double error, double sigma) {
    ++n;
    if (std::abs(error) <= kZ95 * sigma) ++inside;
  }
  void merge(const Coverage& o) {
    n += o.n;
    inside += o.inside;
  }
  /// NaN when empty.
  double fraction() const;
};

}  // namespace gaitcast::validation

#pragma once
/// @file statistics.hpp
/// @brief Small, mergeable statistics used by the validation (paper §V): running moments for
/// Table III, sample quantiles for the Fig. 6 box plots, and interval-coverage counters.

#include <array>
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
/// The same on unsorted values (sorts a copy): for benchmarks and probes reporting p50/p99.
double quantile(std::vector<double> values, double p);

/// Fraction of predictions whose measured value lies inside the predicted 95 % interval,
/// |predicted - measured| <= 1.96 sigma (calibration of the reported uncertainty).
struct Coverage {
  static constexpr double kZ95 = 1.959963984540054;
  /// Histogram of |error| / (kZ95 sigma) on a log scale, 10^-2..10^2 in kBins bins (plus one
  /// below and one above): mergeable, and enough to find the factor on sigma that gives any
  /// coverage (G10) to within 2.3 %.
  static constexpr int kBins = 400;
  std::int64_t n = 0, inside = 0;
  std::array<std::int64_t, kBins + 2> ratio_hist{};
  void add(double error, double sigma) {
    ++n;
    if (std::abs(error) <= kZ95 * sigma) ++inside;
    const double ratio = std::abs(error) / (kZ95 * sigma);
    int bin = kBins + 1;
    if (ratio < 1e-2) bin = 0;
    else if (ratio < 1e2) bin = 1 + std::min(kBins - 1, static_cast<int>((std::log10(ratio) + 2.0) / 4.0 * kBins));
    ++ratio_hist[static_cast<std::size_t>(bin)];
  }
  void merge(const Coverage& o) {
    n += o.n;
    inside += o.inside;
    for (std::size_t i = 0; i < ratio_hist.size(); ++i) ratio_hist[i] += o.ratio_hist[i];
  }
  /// NaN when empty.
  double fraction() const;
  /// The factor f on sigma with which `target` of the errors fall inside the 95 % interval (the
  /// upper edge of the bin where the cumulative count reaches it); NaN when empty, 100 when it
  /// lies beyond the histogram.
  double scale_for(double target) const;
};

}  // namespace gaitcast::validation

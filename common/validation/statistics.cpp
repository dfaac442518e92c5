#include "validation/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gaitcast::validation {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

void Moments::add(double x) {
  ++n_;
  const double d = x - mean_;
  mean_ += d / static_cast<double>(n_);
  m2_ += d * (x - mean_);
}

void Moments::merge(const Moments& o) {
  if (o.n_ == 0) return;
  if (n_ == 0) {
    *this = o;
    return;
  }
  const double na = static_cast<double>(n_), nb = static_cast<double>(o.n_), nt = na + nb;
  const double d = o.mean_ - mean_;
  mean_ += d * nb / nt;
  m2_ += o.m2_ + d * d * na * nb / nt;
  n_ += o.n_;
}

double Moments::mean() const { return n_ > 0 ? mean_ : kNaN; }

double Moments::std() const {
  if (n_ == 0) return kNaN;
  if (n_ == 1) return 0.0;
  return std::sqrt(std::max(0.0, m2_ / static_cast<double>(n_ - 1)));
}

double quantile_sorted(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return kNaN;
  const double pos = p * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  const double a = pos - static_cast<double>(lo);
  return sorted[lo] + a * (sorted[hi] - sorted[lo]);
}

double quantile(std::vector<double> values, double p) {
  std::sort(values.begin(), values.end());
  return quantile_sorted(values, p);
}

double Coverage::scale_for(double target) const {
  if (n == 0) return kNaN;
  const double need = target * static_cast<double>(n);
  std::int64_t cum = 0;
  for (int b = 0; b < kBins + 2; ++b) {
    cum += ratio_hist[static_cast<std::size_t>(b)];
    if (static_cast<double>(cum) >= need) {
      if (b == 0) return 1e-2;
      if (b == kBins + 1) return 1e2;
      return std::pow(10.0, -2.0 + 4.0 * b / kBins);
    }
  }
  return 1e2;
}

double Coverage::fraction() const { return n > 0 ? static_cast<double>(inside) / static_cast<double>(n) : kNaN; }

}  // namespace gaitcast::validation

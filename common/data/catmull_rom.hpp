#pragma once
/// @file catmull_rom.hpp
/// @brief Catmull-Rom interpolation of uniformly sampled values: a cubic Hermite segment with
/// central-difference tangents, exact at the samples and with a continuous first derivative
/// (docs/method.md G60). The one implementation behind the bridge's replay, the synthetic
/// population mean and `gaitcast demo-summary`.

#include <cmath>
#include <cstdint>

namespace gaitcast {

/// Value at fraction a in [0, 1] of the segment from p1 (a = 0) to p2 (a = 1); p0 and p3 are
/// the neighbours that give the tangents (p2 - p0) / 2 and (p3 - p1) / 2.
inline double catmull_rom(double p0, double p1, double p2, double p3, double a) {
  const double a2 = a * a, a3 = a2 * a;
  const double h00 = 2 * a3 - 3 * a2 + 1, h10 = a3 - 2 * a2 + a, h01 = -2 * a3 + 3 * a2, h11 = a3 - a2;
  const double m1 = 0.5 * (p2 - p0), m2 = 0.5 * (p3 - p1);
  return h00 * p1 + h10 * m1 + h01 * p2 + h11 * m2;
}

/// Catmull-Rom through samples y(0) .. y(n - 1) (n >= 1) at the fractional index `pos`. Indices
/// outside 0 .. n - 1 wrap around when `periodic`, else they are clamped to the ends.
template <class Sample>
double catmull_rom_at(const Sample& y, std::int64_t n, double pos, bool periodic) {
  const auto i = static_cast<std::int64_t>(std::floor(pos));
  const double a = pos - static_cast<double>(i);
  auto at = [&](std::int64_t k) {
    if (periodic) {
      k %= n;
      if (k < 0) k += n;
    } else {
      k = k < 0 ? 0 : (k > n - 1 ? n - 1 : k);
    }
    return y(k);
  };
  return catmull_rom(at(i - 1), at(i), at(i + 1), at(i + 2), a);
}

}  // namespace gaitcast

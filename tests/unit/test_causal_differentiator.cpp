#include <gtest/gtest.h>

#include <cmath>

#include "data/causal_differentiator.hpp"

namespace gaitcast {
namespace {

/// A 1 Hz sine's derivative is recovered with the documented lag.
TEST(CausalDifferentiator, RecoversDerivativeWithReportedDelay) {
  for (double rate : {100.0, 500.0}) {
    CausalDifferentiator d(rate, 15.0);
    const double w = 2 * M_PI * 1.0;
    double max_err = 0.0, max_err_uncorrected = 0.0;
    for (int i = 0; i < static_cast<int>(5 * rate); ++i) {
      const double t = i / rate;
      const double v = d.step(std::sin(w * t));
      if (t < 1.0) continue;  // transient
      max_err = std::max(max_err, std::abs(v - w * std::cos(w * (t - d.group_delay_s()))));
      max_err_uncorrected = std::max(max_err_uncorrected, std::abs(v - w * std::cos(w * t)));
    }
    EXPECT_LT(max_err, 0.01 * w) << rate;                 // within 1 % once stamped at t - delay
    EXPECT_GT(max_err_uncorrected, 5 * max_err) << rate;  // the delay matters
  }
}

TEST(CausalDifferentiator, AttenuatesQuantizationNoise) {
  // A 500 Hz encoder with 0.01 deg steps on a slow ramp: raw differences jump by 5 deg/s.
  CausalDifferentiator d(500.0, 15.0);
  const double step = 0.01 * M_PI / 180.0;
  double max_dev = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const double t = i / 500.0;
    const double pos = std::round(0.5 * t / step) * step;  // 0.5 rad/s ramp, quantized
    const double v = d.step(pos);
    if (t > 0.5) max_dev = std::max(max_dev, std::abs(v - 0.5));
  }
  EXPECT_LT(max_dev, 0.15 * 0.5);
}

TEST(CausalDifferentiator, RejectsBadDesign) {
  EXPECT_THROW(CausalDifferentiator(100.0, 60.0), std::invalid_argument);
  EXPECT_THROW(CausalDifferentiator(0.0, 10.0), std::invalid_argument);
  EXPECT_THROW(CausalDifferentiator(100.0, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace gaitcast

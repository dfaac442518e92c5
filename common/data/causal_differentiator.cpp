#include "data/causal_differentiator.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace gaitcast {

namespace {
}

CausalDifferentiator::CausalDifferentiator(double rate_hz, double cutoff_hz) : rate_hz_(rate_hz) {
  if (!(std::isfinite(rate_hz) && rate_hz > 0.0)) {
    throw std::invalid_argument("causal differentiator: rate_hz = " + std::to_string(rate_hz) + " must be > 0");
  }
  if (!(std::isfinite(cutoff_hz) && cutoff_hz > 0.0 && cutoff_hz < 0.5 * rate_hz)) {
    throw std::invalid_argument("causal differentiator: cutoff_hz = " + std::to_string(cutoff_hz) +
                                " is invalid (allowed: (0, rate/2 = " + std::to_string(0.5 * rate_hz) + "))");
  }
  // Bilinear transform of the analog 2nd-order Butterworth wa^2 / (s^2 + sqrt2 wa s + wa^2).
  const double k = 2.0 * rate_hz;
  const double wa = k * std::tan(kPi * cutoff_hz / rate_hz);
  const double k2 = k * k, w2 = wa * wa, r2 = std::sqrt(2.0) * wa * k;
  const double a0 = k2 + r2 + w2;
  b0_ = w2 / a0;
  b1_ = 2.0 * w2 / a0;
  b2_ = w2 / a0;
  a1_ = 2.0 * (w2 - k2) / a0;
  a2_ = (k2 - r2 + w2) / a0;
  delay_s_ = std::sqrt(2.0) / wa + 0.5 / rate_hz;
}

void CausalDifferentiator::reset() {
  started_ = false;
  s1_ = s2_ = prev_ = 0.0;
}

double CausalDifferentiator::step(double position) {
  if (!started_) {
    started_ = true;
    prev_ = position;
    s1_ = s2_ = 0.0;  // steady state for zero velocity
    return 0.0;
  }
  const double d = (position - prev_) * rate_hz_;  // backward difference
  prev_ = position;
  // Transposed direct form II.
  const double y = b0_ * d + s1_;
  s1_ = b1_ * d - a1_ * y + s2_;
  s2_ = b2_ * d - a2_ * y;
  return y;
}

CausalDifferentiator6::CausalDifferentiator6(double rate_hz, double cutoff_hz)
    : ch_{CausalDifferentiator(rate_hz, cutoff_hz), CausalDifferentiator(rate_hz, cutoff_hz),
          CausalDifferentiator(rate_hz, cutoff_hz), CausalDifferentiator(rate_hz, cutoff_hz),
          CausalDifferentiator(rate_hz, cutoff_hz), CausalDifferentiator(rate_hz, cutoff_hz)} {}

void CausalDifferentiator6::reset() {
  for (auto& c : ch_) c.reset();
}

void CausalDifferentiator6::step(const double* position, double* velocity) {
  for (int c = 0; c < kChannels; ++c) velocity[c] = ch_[static_cast<std::size_t>(c)].step(position[c]);
}

}  // namespace gaitcast

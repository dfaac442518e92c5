#pragma once
/// @file hip_peak_detector.hpp
/// @brief Causal detector of the hip flexion peak in late swing (docs/method.md G21): the
/// timer's kinematic stand-in for an IC sensor. A peak is confirmed once the angle has fallen
/// `hysteresis_rad` below its running maximum, so it is known `detection delay` after it happened.

#include "vocabulary/gait_types.hpp"

namespace gaitcast::validation {

struct HipPeakDetectorConfig {
  double hysteresis_rad = 5.0 * kDegToRad;  ///< fall (and rise) that confirms a peak, rad
  double min_interval_s = 0.5;  ///< peaks closer than this to the previous one are ignored, s
};

class HipPeakDetector {
 public:
  explicit HipPeakDetector(const HipPeakDetectorConfig& cfg = {}) : cfg_(cfg) {}
  /// One hip angle sample (flexion +, rad). Returns true when a peak is confirmed now, with its
  /// time in `t_peak_s`.
  bool step(double t_s, double hip_rad, double& t_peak_s);

 private:
  HipPeakDetectorConfig cfg_;
  bool started_ = false, rising_ = false;
  double extreme_ = 0.0, t_extreme_ = 0.0;
  double last_peak_s_ = -1e300;
};

}  // namespace gaitcast::validation

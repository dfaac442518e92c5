#include "validation/peers/hip_peak_detector.hpp"

namespace gaitcast::validation {

bool HipPeakDetector::step(double t_s, double hip_rad, double& t_peak_s) {
  if (!started_) {  // start as if falling: a peak needs a rise of one hysteresis first
    started_ = true;
    rising_ = false;
    extreme_ = hip_rad;
    t_extreme_ = t_s;
    return false;
  }
  if (rising_) {
    if (hip_rad >= extreme_) {
      extreme_ = hip_rad;
      t_extreme_ = t_s;
      return false;
    }
    if (hip_rad > extreme_ - cfg_.hysteresis_rad) return false;
    rising_ = false;  // G21: fell one hysteresis below the maximum -> the maximum was the peak
    const double peak = t_extreme_;
    extreme_ = hip_rad;
    t_extreme_ = t_s;
    if (peak - last_peak_s_ < cfg_.min_interval_s) return false;
    last_peak_s_ = peak;
    t_peak_s = peak;
    return true;
  }
  if (hip_rad <= extreme_) {
    extreme_ = hip_rad;
    t_extreme_ = t_s;
  } else if (hip_rad >= extreme_ + cfg_.hysteresis_rad) {
    rising_ = true;
    extreme_ = hip_rad;
    t_extreme_ = t_s;
  }
  return false;
}

}  // namespace gaitcast::validation

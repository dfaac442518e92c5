#include "encoder_bridge/replay_source.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace gaitcast::bridge {

ReplaySource::ReplaySource(Trial trial, std::string subject_id, double rate_hz, double speed, bool loop)
    : trial_(std::move(trial)), loop_(loop) {
  if (trial_.samples() < 4 || !(trial_.rate_hz > 0.0)) {
    throw std::invalid_argument("trial '" + trial_.path + "' is too short to replay (needs 4 samples)");
  }
  if (!(rate_hz > 0.0) || !(speed > 0.0)) throw std::invalid_argument("replay: rate and speed must be > 0");
  step_s_ = speed / rate_hz;
  period_s_ = static_cast<double>(trial_.samples()) * trial_.dt();
  info_.subject_id = std::move(subject_id);
  info_.has_velocity = false;
  char text[64];
  std::snprintf(text, sizeof text, " (%.4g Hz) x%.4g%s", trial_.rate_hz, speed, loop ? " loop" : "");
  info_.description = "replay " + trial_.path + text;
  events_.step_s = step_s_;
  events_.loop_period_s = loop ? period_s_ : 0.0;
  for (EventMark m : trial_.events) {
    m.time_s -= trial_.time_s(0);  // read() maps tick 0 to the first sample
    if (m.time_s >= 0.0 && (!loop || m.time_s < period_s_)) events_.marks.push_back(m);
  }
}

double ReplaySource::angle_at(Eigen::Index i, int channel) const {
  const Eigen::Index n = trial_.samples();
  if (loop_) {
    i %= n;
    if (i < 0) i += n;
  } else {
    i = std::clamp<Eigen::Index>(i, 0, n - 1);
  }
  return trial_.angles_rad(i, channel);
}

bool ReplaySource::read(std::uint64_t tick, RawReading& out) {
  double t = static_cast<double>(tick) * step_s_;
  const double last = static_cast<double>(trial_.samples() - 1) * trial_.dt();
  if (loop_) {
    t = std::fmod(t, period_s_);
  } else if (t > last + 1e-12) {
    return false;
  }
  const double pos = t * trial_.rate_hz;
  const auto i = static_cast<Eigen::Index>(std::floor(pos));
  const double a = pos - static_cast<double>(i);
  // Catmull-Rom: tangents from central differences; exact at the samples.
  const double a2 = a * a, a3 = a2 * a;
  const double h00 = 2 * a3 - 3 * a2 + 1, h10 = a3 - 2 * a2 + a, h01 = -2 * a3 + 3 * a2, h11 = a3 - a2;
  for (int c = 0; c < 6; ++c) {
    const double p0 = angle_at(i - 1, c), p1 = angle_at(i, c), p2 = angle_at(i + 1, c), p3 = angle_at(i + 2, c);
    const double m1 = 0.5 * (p2 - p0), m2 = 0.5 * (p3 - p1);
    out.angle_rad[static_cast<std::size_t>(c)] = h00 * p1 + h10 * m1 + h01 * p2 + h11 * m2;
  }
  return true;
}

}  // namespace gaitcast::bridge

#include "encoder_bridge/replay_source.hpp"

#include <cstdio>
#include <stdexcept>

namespace gaitcast::bridge {

ReplaySource::ReplaySource(Trial trial, std::string subject_id, double rate_hz, double speed, bool loop)
    : trial_(std::move(trial), loop) {
  if (!(rate_hz > 0.0) || !(speed > 0.0)) throw std::invalid_argument("replay: rate and speed must be > 0");
  step_s_ = speed / rate_hz;
  const Trial& t = trial_.trial();
  info_.subject_id = std::move(subject_id);
  info_.has_velocity = false;
  char text[64];
  std::snprintf(text, sizeof text, " (%.4g Hz) x%.4g%s", t.rate_hz, speed, loop ? " loop" : "");
  info_.description = "replay " + t.path + text;
  events_.step_s = step_s_;
  events_.loop_period_s = loop ? trial_.period_s() : 0.0;
  for (EventMark m : t.events) {
    m.time_s -= t.time_s(0);  // read() maps tick 0 to the first sample
    if (m.time_s >= 0.0 && (!loop || m.time_s < trial_.period_s())) events_.marks.push_back(m);
  }
}

bool ReplaySource::read(std::uint64_t tick, RawReading& out) {
  const double t = static_cast<double>(tick) * step_s_;
  if (!trial_.loop() && t > trial_.last_s() + 1e-12) return false;
  for (int c = 0; c < 6; ++c) out.angle_rad[static_cast<std::size_t>(c)] = trial_.angle_rad(t, c);
  return true;
}

}  // namespace gaitcast::bridge

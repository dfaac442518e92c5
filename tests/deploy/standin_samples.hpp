#pragma once
// Samples the stand-in publisher (gaitcast-dds-probe) sends, as a pure function of the subject
// and the sequence number, so a receiver (a test, `gaitcast record`) can check every value it
// got. Angles are smooth sinusoids within walking ranges; velocities are their derivatives.
#include <cmath>
#include <cstdint>
#include <string>

#include <gaitcast.h>

#include "vocabulary/gait_types.hpp"

namespace gaitcast::standin {

inline constexpr double kStrideHz = 1.0;  // one stride per second
/// Amplitude (rad) and phase (rad) per channel, order hip_l, knee_l, ankle_l, hip_r, knee_r, ankle_r.
inline constexpr double kAmplitude[6] = {0.4, 0.6, 0.25, 0.4, 0.6, 0.25};
inline constexpr double kPhase[6] = {0.0, 1.0, 2.0, kPi, kPi + 1.0, kPi + 2.0};
inline constexpr double kOffset[6] = {0.1, 0.3, 0.0, 0.1, 0.3, 0.0};

/// Stand-in angle of channel c at time t (s since the first sample).
inline double angle_rad(int c, double t) {
  return kOffset[c] + kAmplitude[c] * std::sin(2.0 * kPi * kStrideHz * t + kPhase[c]);
}
inline double velocity_rad_s(int c, double t) {
  return kAmplitude[c] * 2.0 * kPi * kStrideHz * std::cos(2.0 * kPi * kStrideHz * t + kPhase[c]);
}

/// Sample `seq` (from 1) at `rate_hz`, stamped `t0_ns + (seq - 1) / rate`.
inline msg::JointState joint_state(const std::string& subject, std::uint64_t seq, double rate_hz,
                                   std::int64_t t0_ns) {
  msg::JointState s;
  s.subject_id(subject);
  s.seq(seq);
  const double t = static_cast<double>(seq - 1) / rate_hz;
  s.stamp_ns(t0_ns + static_cast<std::int64_t>(std::llround(t * 1e9)));
  for (int c = 0; c < 6; ++c) {
    s.angle_rad()[static_cast<std::size_t>(c)] = angle_rad(c, t);
    s.velocity_rad_s()[static_cast<std::size_t>(c)] = velocity_rad_s(c, t);
    s.angle_valid()[static_cast<std::size_t>(c)] = true;
    s.velocity_valid()[static_cast<std::size_t>(c)] = true;
  }
  return s;
}

inline msg::GaitState gait_state(const std::string& subject, std::uint64_t seq, double rate_hz,
                                 std::int64_t t0_ns) {
  msg::GaitState s;
  s.subject_id(subject);
  s.seq(seq);
  s.joint_seq(seq);
  const double t = static_cast<double>(seq - 1) / rate_hz;
  s.stamp_ns(t0_ns + static_cast<std::int64_t>(std::llround(t * 1e9)));
  s.v_hz(kStrideHz);
  s.s_l(t * kStrideHz);
  s.s_r(t * kStrideHz - 0.5);
  s.locked(true);
  return s;
}

inline msg::GaitEvents gait_events(const std::string& subject, std::uint64_t seq, double rate_hz,
                                   std::int64_t t0_ns) {
  msg::GaitEvents e;
  e.subject_id(subject);
  e.seq(seq);
  e.state_seq(seq);
  e.joint_seq(seq);
  const double t = static_cast<double>(seq - 1) / rate_hz;
  e.stamp_ns(t0_ns + static_cast<std::int64_t>(std::llround(t * 1e9)));
  e.locked(true);
  for (int leg = 0; leg < 2; ++leg) {
    const double phase = std::fmod(t * kStrideHz + 0.5 * leg, 1.0);
    e.legs()[static_cast<std::size_t>(leg)].phase(phase);
    // Next IC at phase 0, FF 0.13, HO 0.43, TO 0.65 (roughly the cmu-walk means).
    const double at[4] = {1.0, 0.13, 0.43, 0.65};
    for (int k = 0; k < 4; ++k) {
      double dt = (at[k] - phase) / kStrideHz;
      if (dt <= 0.0) dt += 1.0 / kStrideHz;
      auto& ev = e.legs()[static_cast<std::size_t>(leg)].events()[static_cast<std::size_t>(k)];
      ev.time_to_next_s(dt);
      ev.time_to_next_std_s(0.01);
      ev.predicted_stamp_ns(e.stamp_ns() + static_cast<std::int64_t>(std::llround(dt * 1e9)));
    }
  }
  return e;
}

}  // namespace gaitcast::standin

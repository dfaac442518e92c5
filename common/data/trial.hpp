#pragma once
/// @file trial.hpp
/// @brief One recorded (or synthetic) walking trial: uniformly sampled joint angles plus events.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "vocabulary/gait_types.hpp"

namespace gaitcast {

/// One detected or derived gait event of one leg.
struct EventMark {
  double time_s = 0.0;
  Leg leg = Leg::Left;
  GaitEvent event = GaitEvent::IC;
};

/// Row-major time x channel matrix; channel order is gaitcast::channel() (eq. 27).
using ChannelMatrix = Eigen::Matrix<double, Eigen::Dynamic, kChannels>;

/// A trial as loaded from disk. Invariants (enforced by the loaders): time_s is strictly
/// increasing and uniform at rate_hz, every value finite, events sorted by time and inside
/// [time_s.front(), time_s.back()].
struct Trial {
  std::string subject_id;   ///< file name up to the first '_'
  std::string trial_name;   ///< file stem, e.g. "cmu39_07"
  std::string path;         ///< angles file
  std::string events_path;  ///< events file
  double rate_hz = 0.0;
  Eigen::VectorXd time_s;
  ChannelMatrix angles_rad;       ///< joint angles, radians (files hold degrees)
  std::vector<EventMark> events;  ///< sorted by time

  Eigen::Index samples() const { return time_s.size(); }
  double dt() const { return rate_hz > 0.0 ? 1.0 / rate_hz : 0.0; }
  double duration_s() const { return samples() > 1 ? time_s(samples() - 1) - time_s(0) : 0.0; }
};

}  // namespace gaitcast

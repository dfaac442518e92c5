#pragma once
/// @file trial_resampler.hpp
/// @brief A trial's joint angles at any time: Catmull-Rom between its samples (G60), looped
/// (period samples * dt) or held at its ends. What the encoder-bridge replays and what
/// `gaitcast demo-summary` compares the replay with.

#include <stdexcept>
#include <utility>

#include "data/catmull_rom.hpp"
#include "data/trial.hpp"

namespace gaitcast {

class TrialResampler {
 public:
  /// Throws std::invalid_argument for a trial with fewer than 4 samples or no rate.
  TrialResampler(Trial trial, bool loop) : trial_(std::move(trial)), loop_(loop) {
    if (trial_.samples() < 4 || !(trial_.rate_hz > 0.0)) {
      throw std::invalid_argument("trial '" + trial_.path + "' is too short to resample (needs 4 samples)");
    }
  }
  const Trial& trial() const { return trial_; }
  bool loop() const { return loop_; }
  /// The loop's period: samples * dt (the last sample is followed by the first one dt later).
  double period_s() const { return static_cast<double>(trial_.samples()) * trial_.dt(); }
  /// Time of the last sample, from the first one.
  double last_s() const { return static_cast<double>(trial_.samples() - 1) * trial_.dt(); }
  /// `t` wrapped into [0, period) when looping; unchanged otherwise.
  double wrap(double t) const {
    if (!loop_) return t;
    t = std::fmod(t, period_s());
    return t < 0.0 ? t + period_s() : t;
  }
  /// Angle of `channel` in rad at time `t` from the first sample (wrapped when looping, the end
  /// samples held outside the trial otherwise).
  double angle_rad(double t, int channel) const {
    const auto& a = trial_.angles_rad;
    return catmull_rom_at([&](std::int64_t k) { return a(static_cast<Eigen::Index>(k), channel); },
                          static_cast<std::int64_t>(trial_.samples()), wrap(t) * trial_.rate_hz, loop_);
  }

 private:
  Trial trial_;
  bool loop_;
};

}  // namespace gaitcast

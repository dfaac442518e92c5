#pragma once
/// @file peer_training.hpp
/// @brief Fits the peers' free constants on a fold's training trials only (docs/method.md
/// G21–G22): the timer's hip-peak-to-IC offset, the oscillators' initial ω and α₁, their phase
/// offset at IC, and ν, η from a small grid by the phase RMSE on the training trials.

#include <vector>

#include "data/trial_io.hpp"
#include "model/gait_model.hpp"
#include "validation/peers/adaptive_oscillator.hpp"
#include "validation/peers/timer_peer.hpp"

namespace gaitcast::validation {

struct PeerTrainingConfig {
  std::vector<double> nu_grid{2.5, 5.0, 10.0, 20.0, 40.0};  ///< ν candidates (peer-baselines.md: 5–50)
  std::vector<double> eta_grid{0.5, 1.0, 2.0, 5.0};    ///< η candidates (0.5–5)
  int oscillators = 5;                                  ///< M
  double detector_hysteresis_rad = 5.0 * kDegToRad;
  double detector_min_interval_strides = 0.5;  ///< refractory time, fraction of the mean stride
};

/// The fitted peers and what the fit saw.
struct PeerSettings {
  TimerConfig timer;
  OscillatorConfig oscillator;
  int timer_offset_pairs = 0;               ///< hip peaks paired with a true IC
  double oscillator_train_phase_rmse_pct = 0.0;  ///< at the chosen ν, η
};

/// `sensed`: which events the foot sensor delivers (all false = no sensor). `model`: the fold's
/// model, for the mean stride and event timings. Throws std::invalid_argument when the training
/// set has no complete stride.
PeerSettings train_peers(const Dataset& train, const GaitModel& model, const std::array<bool, kEvents>& sensed,
                         const PeerTrainingConfig& cfg = {});

/// Phase interpolated between the true ICs of `leg` (cycles in [0, 1)); NaN outside them.
double ic_interpolated_phase(const std::vector<double>& ic_times, double t);
/// Sorted true IC times of `leg` in a trial.
std::vector<double> true_ic_times(const Trial& trial, Leg leg);
/// Trial start + the first complete IC→IC stride (either leg), as TrialTruth::warmup_end_s.
double peer_warmup_end_s(const Trial& trial, double fallback_stride_s);

}  // namespace gaitcast::validation

#pragma once
/// @file synth.hpp
/// @brief Synthetic "virtual subjects": realistic bilateral sagittal gait with known truth.
///
/// Used by the demo and by every test that must know the true phase, stride time and events,
/// and whenever ../shared is absent. Curves resemble normal adult gait: hip about -15..+30 deg,
/// knee 0..65 deg, ankle about -20..+15 deg, TO near 60 % of the stride.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "data/trial.hpp"

namespace gaitcast {

/// Subject-specific shape: the population mean gait deformed by a few smooth modes.
struct SynthSubject {
  std::string subject_id = "synth01";
  double preferred_stride_s = 1.1;   ///< stride time at the preferred speed
  double phase_offset = 0.5;         ///< s_l - s_r; near 0.5, small asymmetry
  std::vector<double> shape_modes;   ///< coefficients of the smooth shape modes (~N(0,1))
  double amplitude_scale = 1.0;      ///< overall range-of-motion scale
  std::array<double, kChannels> angle_offset_deg{};  ///< calibration offsets per channel
};

struct SynthConfig {
  double duration_s = 60.0;
  double rate_hz = 100.0;
  std::uint64_t seed = 1;
  double stride_jitter = 0.02;        ///< relative stride-to-stride std of stride time
  double shape_jitter = 0.15;         ///< stride-to-stride std of the shape modes
  double speed_drift = 0.05;          ///< relative amplitude of slow speed changes
  double speed_drift_period_s = 40.0;
  double noise_deg = 0.2;             ///< white sensor noise on angles (std, degrees)
  double dropout_rate_hz = 0.0;       ///< expected dropouts per second (0 = none)
  double dropout_length_s = 0.1;      ///< length of each dropout (samples set to NaN)
};

/// Ground truth for every sample of a synthetic trial.
struct SynthTruth {
  Eigen::VectorXd phase_l;       ///< unwrapped normalized time s_l (integers at left IC)
  Eigen::VectorXd phase_r;       ///< unwrapped s_r (integers at right IC)
  Eigen::VectorXd stride_time_s; ///< instantaneous stride time T = 1/v
  ChannelMatrix velocity;        ///< noise-free joint velocities, rad/s
  std::vector<bool> dropped;     ///< sample is inside a dropout (angles NaN in the trial)
};

struct SynthTrial {
  Trial trial;  ///< same layout as a loaded file; events exact (from the true phase)
  SynthTruth truth;
};

/// A random but plausible subject (deterministic for a seed).
SynthSubject random_subject(const std::string& subject_id, std::uint64_t seed);
/// Generates one walk. Deterministic for (subject, config).
SynthTrial synthesize_walk(const SynthSubject& subject, const SynthConfig& config);
/// Writes the trial in the shared-data format plus `<name>_truth.csv` (time_s, s_l, s_r,
/// stride_time_s); load_dataset() lists `_truth.csv` files as companions, not trials.
/// Samples inside dropouts are NaN in `trial.angles_rad` (for streaming tests); they are
/// written as the noise-free value so the files stay loadable.
void write_synth_trial(const SynthTrial& st, const std::string& dir);

}  // namespace gaitcast

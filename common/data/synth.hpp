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

/// Number of smooth subject shape modes (SynthSubject::shape_modes may hold fewer; missing
/// coefficients are 0). See synth_curves.hpp for what each mode does.
constexpr int kSynthShapeModes = 4;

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
  double duration_s = 60.0;           ///< s; samples at i / rate_hz for i = 0..floor(duration·rate)
  double rate_hz = 100.0;             ///< sampling rate (10..10000)
  std::uint64_t seed = 1;             ///< with the subject id, seeds every random stream
  double stride_jitter = 0.02;        ///< relative stride-to-stride std of stride time
  double shape_jitter = 0.15;         ///< stride-to-stride std of the shape modes
  double speed_drift = 0.05;          ///< relative amplitude of slow speed changes
  double speed_drift_period_s = 40.0; ///< period of the slowest drift component, s
  double noise_deg = 0.2;             ///< white sensor noise on angles (std, degrees)
  double dropout_rate_hz = 0.0;       ///< expected dropouts per second (0 = none)
  double dropout_length_s = 0.1;      ///< length of each dropout (samples set to NaN)
  // Speed: r(t) = speed_ratio · drift(t) · step(t) relative to the preferred speed; the
  // stride time is T = preferred_stride_s · r^-0.5 (cadence grows with speed).
  double speed_ratio = 1.0;           ///< walking speed / preferred speed (0.4..2)
  double speed_step_at_s = -1.0;      ///< start of a sudden speed change, s; < 0 = none
  double speed_step_ratio = 1.0;      ///< speed after the change / before it
  double speed_step_ramp_s = 1.0;     ///< duration of the change (smooth ramp), s
  // Stop: decelerate over stop_ramp_s, stand still (angles blend to a standing posture, phase
  // frozen, stride time infinite), then restart over stop_ramp_s.
  double stop_at_s = -1.0;            ///< start of the deceleration, s; < 0 = no stop
  double stop_duration_s = 3.0;       ///< time standing still, s
  double stop_ramp_s = 1.0;           ///< deceleration and re-acceleration time, s
  double event_jitter = 0.005;        ///< std of per-stride event fractions not explained by shape
  double phase_offset_jitter = 0.005; ///< stride-to-stride std of s_l - s_r
  std::string trial_suffix = "walk";  ///< trial name is <subject_id>_<trial_suffix>
};

/// Ground truth for every sample of a synthetic trial.
struct SynthTruth {
  Eigen::VectorXd phase_l;       ///< unwrapped normalized time s_l (integers at left IC)
  Eigen::VectorXd phase_r;       ///< unwrapped s_r (integers at right IC)
  Eigen::VectorXd stride_time_s; ///< instantaneous stride time T = 1/v (+inf standing still)
  ChannelMatrix velocity;        ///< noise-free joint velocities, rad/s
  std::vector<bool> dropped;     ///< sample is inside a dropout (angles NaN in the trial)
  ChannelMatrix angles_rad;      ///< noise-free angles (with calibration offsets), rad
  Eigen::VectorXd phase_rate_hz; ///< v = ds_l/dt = 1/T (0 while standing still)
  Eigen::VectorXd speed_ratio;   ///< walking speed / the subject's preferred speed
};

struct SynthTrial {
  Trial trial;  ///< same layout as a loaded file; events exact (from the true phase)
  SynthTruth truth;
};

/// A random but plausible subject, deterministic for (subject_id, seed); different ids give
/// different subjects for the same seed. The id must not contain '_' (file naming).
SynthSubject random_subject(const std::string& subject_id, std::uint64_t seed);
/// Generates one walk. Deterministic for (subject, config); each random quantity has its own
/// stream drawn in stride/sample order, so a walk is the prefix of a longer one with the same
/// settings (unless it ends while standing still). Throws std::invalid_argument on a bad
/// subject or config. Cost ~25 ms per 120 s at 100 Hz.
SynthTrial synthesize_walk(const SynthSubject& subject, const SynthConfig& config);
/// Writes the trial in the shared-data format plus `<name>_truth.csv` (time_s, s_l, s_r,
/// stride_time_s; `inf` while standing still); load_dataset() lists `_truth.csv` files as
/// companions, not trials.
/// Samples inside dropouts are NaN in `trial.angles_rad` (for streaming tests); they are
/// written as the noise-free value so the files stay loadable.
void write_synth_trial(const SynthTrial& st, const std::string& dir);

/// Throw std::invalid_argument naming the field, its value and the allowed range.
void validate_synth_subject(const SynthSubject& subject);
void validate_synth_config(const SynthConfig& config);

/// Population mean angle (degrees, no calibration offset) of a joint at normalized time s (period 1, IC at 0): the
/// curve of a subject with all modes 0 and amplitude_scale 1 at the preferred speed.
double synth_mean_angle_deg(Joint joint, double s);
/// d/ds of that curve in rad per stride: T·q̇ (paper eq. 1) of the mean subject. The mean of
/// T·q̇ over random subjects equals it to first order (modes are zero-mean; the event warp
/// is nonlinear), which is what a model trained on synthetic subjects should recover.
double synth_mean_normalized_velocity(Joint joint, double s);
/// Expected T·q̇ (rad per stride) at s over random_subject()'s population at the preferred
/// speed, with the default stride-to-stride shape jitter: the curve the mean b(s) of a model
/// trained on many synthetic subjects converges to. It differs from the mean subject's curve
/// by up to ~6 % of the peak (ankle push-off): averaging over event timing smooths sharp
/// features. Computed once (800 antithetic subjects on a 256-point grid, periodic cubic
/// interpolation; Monte Carlo error < 0.5 % of the peak), ~0.1 s on the first call.
double synth_population_mean_normalized_velocity(Joint joint, double s);
/// Population mean normalized time of FF, HO, TO at the preferred speed (IC: 0); exact for
/// the random_subject() population (shifts are odd in the zero-mean modes).
double synth_mean_event_timing(GaitEvent event);

}  // namespace gaitcast

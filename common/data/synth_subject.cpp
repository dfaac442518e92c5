/// @file synth_subject.cpp
/// @brief Random virtual subjects, validation of subjects and configs, population means.

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "data/catmull_rom.hpp"
#include "data/synth.hpp"
#include "data/synth_curves.hpp"
#include "data/synth_rng.hpp"

namespace gaitcast {
namespace {

void require_range(const char* what, const char* key, double value, double lo, double hi) {
  if (value >= lo && value <= hi) return;  // also rejects NaN
  std::ostringstream msg;
  msg << what << ": " << key << " = " << value << " is outside [" << lo << ", " << hi << "]";
  throw std::invalid_argument(msg.str());
}

void require_name(const char* what, const char* key, const std::string& value, bool allow_underscore) {
  const bool bad_char = value.find_first_of(allow_underscore ? "/\\ \t\n" : "_/\\ \t\n") != std::string::npos;
  if (!value.empty() && !bad_char) return;
  throw std::invalid_argument(std::string(what) + ": " + key + " = '" + value + "' must be non-empty" +
                              (allow_underscore ? "" : ", without '_'") +
                              " and without path separators or spaces (file names are <subject>_<trial>)");
}

double clamped_normal(synth_detail::Rng& rng, double mean, double sd, double lo, double hi) {
  return std::clamp(mean + sd * rng.normal(), lo, hi);
}

}  // namespace

SynthSubject random_subject(const std::string& subject_id, std::uint64_t seed) {
  require_name("synth subject", "subject_id", subject_id, false);
  synth_detail::Rng rng = synth_detail::make_rng(seed, subject_id, synth_detail::Stream::Subject);
  SynthSubject s;
  s.subject_id = subject_id;
  // Adults at their preferred speed: stride time ~1.0-1.25 s (cadence ~96-120 steps/min).
  s.preferred_stride_s = clamped_normal(rng, 1.12, 0.07, 0.98, 1.28);
  // Step-time asymmetry of healthy adults is ~1-2 % of the stride.
  s.phase_offset = clamped_normal(rng, 0.5, 0.01, 0.47, 0.53);
  s.shape_modes.resize(kSynthShapeModes);
  for (double& z : s.shape_modes) z = clamped_normal(rng, 0.0, 1.0, -3.0, 3.0);
  s.amplitude_scale = clamped_normal(rng, 1.0, 0.06, 0.85, 1.15);
  // Marker placement / sensor mounting offsets: a few degrees per channel.
  for (double& o : s.angle_offset_deg) o = clamped_normal(rng, 0.0, 2.5, -8.0, 8.0);
  return s;
}

void validate_synth_subject(const SynthSubject& s) {
  const char* what = "synth subject";
  require_name(what, "subject_id", s.subject_id, false);
  require_range(what, "preferred_stride_s", s.preferred_stride_s, 0.6, 2.5);
  require_range(what, "phase_offset", s.phase_offset, 0.35, 0.65);
  require_range(what, "amplitude_scale", s.amplitude_scale, 0.5, 1.5);
  if (s.shape_modes.size() > static_cast<std::size_t>(kSynthShapeModes))
    throw std::invalid_argument("synth subject: shape_modes has " + std::to_string(s.shape_modes.size()) +
                                " coefficients, at most " + std::to_string(kSynthShapeModes) + " allowed");
  for (double z : s.shape_modes) require_range(what, "shape_modes[i]", z, -5.0, 5.0);
  for (double o : s.angle_offset_deg) require_range(what, "angle_offset_deg[i]", o, -45.0, 45.0);
}

void validate_synth_config(const SynthConfig& c) {
  const char* what = "synth config";
  require_range(what, "duration_s", c.duration_s, 1e-3, 86400.0);
  require_range(what, "rate_hz", c.rate_hz, 10.0, 10000.0);
  require_range(what, "stride_jitter", c.stride_jitter, 0.0, 0.2);
  require_range(what, "shape_jitter", c.shape_jitter, 0.0, 2.0);
  require_range(what, "speed_drift", c.speed_drift, 0.0, 0.5);
  require_range(what, "speed_drift_period_s", c.speed_drift_period_s, 1.0, 1e5);
  require_range(what, "noise_deg", c.noise_deg, 0.0, 20.0);
  require_range(what, "dropout_rate_hz", c.dropout_rate_hz, 0.0, 10.0);
  require_range(what, "dropout_length_s", c.dropout_length_s, 1e-6, 10.0);
  require_range(what, "speed_ratio", c.speed_ratio, 0.4, 2.0);
  require_range(what, "speed_step_at_s", c.speed_step_at_s, -1e300, 1e300);  // finite
  require_range(what, "speed_step_ratio", c.speed_step_ratio, 0.25, 4.0);
  require_range(what, "speed_step_ramp_s", c.speed_step_ramp_s, 1e-3, 600.0);
  // The speed model (and the stride-time / stance-fraction trends) is for walking speeds.
  const double lowest = c.speed_ratio * std::min(1.0, c.speed_step_at_s >= 0 ? c.speed_step_ratio : 1.0) *
                        (1.0 - c.speed_drift);
  const double highest = c.speed_ratio * std::max(1.0, c.speed_step_at_s >= 0 ? c.speed_step_ratio : 1.0) *
                         (1.0 + c.speed_drift);
  require_range(what, "lowest speed_ratio reached (speed_ratio, speed_step_ratio, speed_drift)", lowest, 0.3, 2.5);
  require_range(what, "highest speed_ratio reached (speed_ratio, speed_step_ratio, speed_drift)", highest, 0.3, 2.5);
  require_range(what, "stop_at_s", c.stop_at_s, -1e300, 1e300);
  require_range(what, "stop_duration_s", c.stop_duration_s, 0.0, 86400.0);
  require_range(what, "stop_ramp_s", c.stop_ramp_s, 0.05, 10.0);
  require_range(what, "event_jitter", c.event_jitter, 0.0, 0.03);
  require_range(what, "phase_offset_jitter", c.phase_offset_jitter, 0.0, 0.03);
  require_name(what, "trial_suffix", c.trial_suffix, true);
}

double synth_mean_angle_deg(Joint joint, double s) {
  double v = 0.0, d = 0.0;
  synth_detail::mean_curve_deg(static_cast<int>(joint), s - std::floor(s), &v, &d);
  return v;
}

double synth_mean_normalized_velocity(Joint joint, double s) {
  double v = 0.0, d = 0.0;
  synth_detail::mean_curve_deg(static_cast<int>(joint), s - std::floor(s), &v, &d);
  return d * kDegToRad;
}

double synth_population_mean_normalized_velocity(Joint joint, double s) {
  constexpr int kPoints = 256, kPairs = 400;
  using Grid = std::array<std::array<double, kPoints>, kJointsPerLeg>;
  static const Grid grid = [] {
    Grid g{};
    synth_detail::Rng rng(0x6761697463617374ull);  // fixed: the result is a constant of the model
    const double jitter = SynthConfig{}.shape_jitter;
    for (int p = 0; p < kPairs; ++p) {
      std::array<double, kSynthShapeModes> z;
      for (double& x : z) x = std::clamp(rng.normal(), -3.0, 3.0) + jitter * rng.normal();
      for (double sign : {1.0, -1.0}) {  // antithetic pairs cancel the first-order MC error
        std::array<double, kSynthShapeModes> zs;
        for (int m = 0; m < kSynthShapeModes; ++m) zs[m] = sign * z[m];
        const synth_detail::FeatureVec<double> f = synth_detail::stride_features(zs, 1.0, 1.0);
        synth_detail::FeatureVec<synth_detail::Dual> fd;
        for (int i = 0; i < synth_detail::kFeatureCount; ++i) fd[i] = f[i];
        for (int i = 0; i < kPoints; ++i) {
          const auto a = synth_detail::leg_angles_deg(synth_detail::Dual(double(i) / kPoints, 1.0), fd);
          for (int j = 0; j < kJointsPerLeg; ++j) g[j][i] += a[j].d * kDegToRad / (2.0 * kPairs);
        }
      }
    }
    return g;
  }();
  // Periodic Catmull-Rom interpolation between grid points (G60).
  const auto& y = grid[static_cast<int>(joint)];
  return catmull_rom_at([&](std::int64_t k) { return y[static_cast<std::size_t>(k)]; }, kPoints,
                        (s - std::floor(s)) * kPoints, true);
}

double synth_mean_event_timing(GaitEvent event) {
  if (event == GaitEvent::IC) return 0.0;
  return synth_detail::kMeanEventFraction[model_event_index(event)];
}

}  // namespace gaitcast

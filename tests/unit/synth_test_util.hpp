#pragma once
// Helpers shared by the synthetic-gait tests (test_synth.cpp, test_synth_truth.cpp).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <vector>

#include "data/synth.hpp"

namespace gaitcast::synth_test {

inline double deg(double rad) { return rad * kRadToDeg; }

/// Noise-free, offset-free configuration for shape checks.
inline SynthConfig clean_config(double duration_s = 60.0, double rate_hz = 100.0) {
  SynthConfig c;
  c.duration_s = duration_s;
  c.rate_hz = rate_hz;
  c.noise_deg = 0.0;
  return c;
}

inline SynthSubject subject_without_offsets(int index, std::uint64_t seed = 7) {
  char id[16];
  std::snprintf(id, sizeof id, "synth%02d", index);
  SynthSubject s = random_subject(id, seed);
  s.angle_offset_deg.fill(0.0);
  return s;
}

/// Linear interpolation of a sampled series at time t (uniform grid starting at 0).
inline double sample_at(const Eigen::VectorXd& x, double rate_hz, double t) {
  const double pos = t * rate_hz;
  const auto i = std::min<Eigen::Index>(static_cast<Eigen::Index>(std::floor(pos)), x.size() - 2);
  const double a = pos - static_cast<double>(i);
  return x(i) * (1.0 - a) + x(i + 1) * a;
}

/// Cubic Hermite interpolation of a sampled angle with its exact derivative (error ~dt⁴).
inline double hermite_at(const Eigen::VectorXd& x, const Eigen::VectorXd& xd, double rate_hz, double t) {
  const double pos = t * rate_hz;
  const auto i = std::min<Eigen::Index>(static_cast<Eigen::Index>(std::floor(pos)), x.size() - 2);
  const double a = pos - static_cast<double>(i), h = 1.0 / rate_hz;
  const double a2 = a * a, a3 = a2 * a;
  return (2 * a3 - 3 * a2 + 1) * x(i) + (a3 - 2 * a2 + a) * h * xd(i) + (-2 * a3 + 3 * a2) * x(i + 1) +
         (a3 - a2) * h * xd(i + 1);
}

inline const Eigen::VectorXd& phase_of(const SynthTruth& truth, Leg leg) {
  return leg == Leg::Left ? truth.phase_l : truth.phase_r;
}

/// Normalized timing (fraction of the stride) of every FF/HO/TO event, from the true phase.
inline std::vector<double> measured_fractions(const SynthTrial& st, GaitEvent ev) {
  std::vector<double> out;
  for (const EventMark& e : st.trial.events) {
    if (e.event != ev) continue;
    const double s = sample_at(phase_of(st.truth, e.leg), st.trial.rate_hz, e.time_s);
    out.push_back(s - std::floor(s));
  }
  return out;
}

inline double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / v.size(); }

inline std::vector<double> ic_times(const SynthTrial& st, Leg leg) {
  std::vector<double> t;
  for (const EventMark& e : st.trial.events)
    if (e.leg == leg && e.event == GaitEvent::IC) t.push_back(e.time_s);
  return t;
}

}  // namespace gaitcast::synth_test

#pragma once
// Synthetic walks with known truth for the peer-baseline tests (test_peers_*.cpp).

#include <algorithm>
#include <cmath>
#include <vector>

#include "data/synth.hpp"
#include "data/trial_io.hpp"
#include "learning/training.hpp"
#include "validation/peers/peer_runner.hpp"
#include "validation/peers/peer_training.hpp"

namespace gaitcast::peer_test {

/// A steady walk: no stride-to-stride variation, no drift, no sensor noise.
inline SynthTrial steady_walk(const std::string& id, double stride_s, double duration_s = 40.0, std::uint64_t seed = 3) {
  SynthSubject s = random_subject(id, seed);
  s.preferred_stride_s = stride_s;
  SynthConfig c;
  c.duration_s = duration_s;
  c.rate_hz = 100.0;
  c.seed = seed;
  c.stride_jitter = c.shape_jitter = c.speed_drift = c.noise_deg = 0.0;
  c.event_jitter = c.phase_offset_jitter = 0.0;
  return synthesize_walk(s, c);
}

/// A normal synthetic walk (variability and noise at the generator's defaults).
inline SynthTrial normal_walk(const std::string& id, std::uint64_t seed, double duration_s = 30.0) {
  SynthConfig c;
  c.duration_s = duration_s;
  c.seed = seed;
  return synthesize_walk(random_subject(id, seed), c);
}

/// The trial's true events of the given types, arriving `delay_s` after they happened.
inline std::vector<validation::ArrivingEvent> sensed_events(const Trial& t, std::array<bool, kEvents> types,
                                                            double delay_s) {
  std::vector<validation::ArrivingEvent> out;
  for (const EventMark& e : t.events)
    if (types[static_cast<std::size_t>(e.event)]) out.push_back({{e.time_s, e.leg, e.event}, e.time_s + delay_s});
  return out;
}

inline std::array<bool, kEvents> only_ic() { return {true, false, false, false}; }

/// True time of the first event of `leg`, type `ev`, strictly after t (NaN when none).
inline double true_next(const Trial& t, Leg leg, GaitEvent ev, double after) {
  for (const EventMark& e : t.events)
    if (e.leg == leg && e.event == ev && e.time_s > after) return e.time_s;
  return std::numeric_limits<double>::quiet_NaN();
}

/// True phase (fraction of a cycle) of `leg` at time t, from the generator's truth.
inline double sample_phase(const SynthTrial& st, Leg leg, double t) {
  const Eigen::VectorXd& ph = leg == Leg::Left ? st.truth.phase_l : st.truth.phase_r;
  const double pos = t * st.trial.rate_hz;
  const auto i = std::min<Eigen::Index>(static_cast<Eigen::Index>(std::floor(pos)), ph.size() - 2);
  const double a = pos - static_cast<double>(i);
  const double s = ph(i) * (1.0 - a) + ph(i + 1) * a;
  return s - std::floor(s);
}

/// A small fold model (m = 2) for the mean stride and event timings the peers take from it.
inline GaitModel small_model(const Dataset& train) {
  TrainingConfig c;
  c.modes = 2;
  return train_model(train, c);
}

inline double median_abs(std::vector<double> v) {
  for (double& x : v) x = std::abs(x);
  std::sort(v.begin(), v.end());
  return v.empty() ? HUGE_VAL : v[v.size() / 2];
}

}  // namespace gaitcast::peer_test

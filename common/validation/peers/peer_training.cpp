#include "validation/peers/peer_training.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace gaitcast::validation {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kTwoPi = 2.0 * kPi;
double frac(double x) { return x - std::floor(x); }
double wrap(double d) { return d - std::floor(d + 0.5); }

Vector6 row(const Trial& t, Eigen::Index i) { return t.angles_rad.row(i).transpose(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// G21: IC − hip flexion peak, median over every causally detected peak of the training trials
/// with a true IC of that leg within ±0.4 mean strides.
double learn_ic_offset(const Dataset& train, const HipPeakDetectorConfig& det, double stride_s, int& pairs) {
  std::vector<double> d;
  for (const Trial& trial : train.trials)
    for (Leg leg : kAllLegs) {
      const std::vector<double> ic = true_ic_times(trial, leg);
      if (ic.empty()) continue;
      HipPeakDetector detector(det);
      for (Eigen::Index i = 0; i < trial.samples(); ++i) {
        double t_peak = 0.0;
        if (!detector.step(trial.time_s(i), trial.angles_rad(i, channel(leg, Joint::Hip)), t_peak)) continue;
        const auto it = std::min_element(ic.begin(), ic.end(), [&](double a, double b) {
          return std::abs(a - t_peak) < std::abs(b - t_peak);
        });
        if (std::abs(*it - t_peak) <= 0.4 * stride_s) d.push_back(*it - t_peak);
      }
    }
  pairs = static_cast<int>(d.size());
  return d.empty() ? 0.0 : median(d);
}

/// Runs the oscillators (offset 0) over the training trials; learns the offset as the circular
/// mean of the raw phase at the true ICs after the warm-up and returns the phase RMSE (% of a
/// cycle) there against the IC-interpolated phase.
double fit_oscillator(const Dataset& train, OscillatorConfig& oc, double stride_s) {
  oc.ic_phase_offset = 0.0;
  oc.sensed_ic = false;
  std::vector<std::pair<double, double>> samples;  // raw phase, true phase
  double c = 0.0, s = 0.0;
  for (const Trial& trial : train.trials) {
    const double warm = peer_warmup_end_s(trial, stride_s);
    AdaptiveOscillatorPeer peer(oc);
    std::array<std::vector<double>, kLegs> ic{true_ic_times(trial, Leg::Left), true_ic_times(trial, Leg::Right)};
    std::array<std::size_t, kLegs> next_ic{};
    for (Eigen::Index i = 0; i < trial.samples(); ++i) {
      const double t = trial.time_s(i);
      peer.on_sample(t, row(trial, i));
      for (Leg leg : kAllLegs) {
        const auto l = static_cast<std::size_t>(leg);
        const double raw = peer.raw_phase(leg);
        // The IC falls between samples: the raw phase there, back-extrapolated with ω.
        while (next_ic[l] < ic[l].size() && ic[l][next_ic[l]] <= t) {
          const double t_ic = ic[l][next_ic[l]++];
          if (t_ic < warm) continue;
          const double a = kTwoPi * (raw - peer.omega(leg) * (t - t_ic) / kTwoPi);
          c += std::cos(a);
          s += std::sin(a);
        }
        const double tp = ic_interpolated_phase(ic[l], t);
        if (t >= warm && std::isfinite(tp)) samples.emplace_back(raw, tp);
      }
    }
  }
  if (samples.empty() || (c == 0.0 && s == 0.0)) return kNaN;
  oc.ic_phase_offset = frac(std::atan2(s, c) / kTwoPi);
  double sq = 0.0;
  for (const auto& [raw, tp] : samples) {
    const double e = wrap(frac(raw - oc.ic_phase_offset) - tp);
    sq += e * e;
  }
  return 100.0 * std::sqrt(sq / static_cast<double>(samples.size()));
}

}  // namespace

std::vector<double> true_ic_times(const Trial& trial, Leg leg) {
  std::vector<double> out;
  for (const EventMark& e : trial.events)
    if (e.leg == leg && e.event == GaitEvent::IC) out.push_back(e.time_s);
  std::sort(out.begin(), out.end());
  return out;
}

double ic_interpolated_phase(const std::vector<double>& ic, double t) {
  if (ic.size() < 2 || t < ic.front() || t >= ic.back()) return kNaN;
  const auto it = std::upper_bound(ic.begin(), ic.end(), t);
  const double a = *(it - 1), b = *it;
  return (t - a) / (b - a);
}

double peer_warmup_end_s(const Trial& trial, double fallback_stride_s) {
  const double t0 = trial.samples() ? trial.time_s(0) : 0.0;
  double best_start = HUGE_VAL, dur = fallback_stride_s;
  for (Leg leg : kAllLegs) {
    const std::vector<double> ic = true_ic_times(trial, leg);
    if (ic.size() >= 2 && ic[0] < best_start) {
      best_start = ic[0];
      dur = ic[1] - ic[0];
    }
  }
  return t0 + dur;
}

PeerSettings train_peers(const Dataset& train, const GaitModel& model, const std::array<bool, kEvents>& sensed,
                         const PeerTrainingConfig& cfg) {
  const double stride_s = model.stats().stride_time_mean_s;
  if (!(stride_s > 0.0)) throw std::invalid_argument("peers: the model's mean stride time must be > 0");
  PeerSettings out;
  std::array<double, kEvents> timing{};
  for (GaitEvent ev : kAllEvents)  // an event the model lacks is never scored; 0.5 keeps configs valid
    timing[static_cast<std::size_t>(ev)] = model.has_event(ev) ? model.mean_event_phase(ev) : (ev == GaitEvent::IC ? 0.0 : 0.5);

  TimerConfig& tc = out.timer;
  tc.sensed = sensed;
  tc.mean_event_phase = timing;
  tc.detector.hysteresis_rad = cfg.detector_hysteresis_rad;
  tc.detector.min_interval_s = cfg.detector_min_interval_strides * stride_s;
  tc.ic_offset_s = learn_ic_offset(train, tc.detector, stride_s, out.timer_offset_pairs);
  if (!sensed[static_cast<std::size_t>(GaitEvent::IC)] && out.timer_offset_pairs == 0)
    throw std::invalid_argument("peers: no hip flexion peak of the training trials lies near a true IC");

  OscillatorConfig base;
  base.oscillators = cfg.oscillators;
  base.mean_event_phase = timing;
  base.omega_hold_s = std::min(stride_s, 10.0);
  // G22: ω bounded to the training strides with margin (1/0.6 faster, 1.6x slower): outside it
  // the pool has locked onto a harmonic, not a walking frequency.
  const ModelTrainingStats& st = model.stats();
  if (st.stride_time_min_s > 0.0 && st.stride_time_max_s >= st.stride_time_min_s) {
    base.omega_min_rad_s = kTwoPi / (1.6 * st.stride_time_max_s);
    base.omega_max_rad_s = kTwoPi / (0.6 * st.stride_time_min_s);
  }
  base.omega0_rad_s = std::clamp(kTwoPi / stride_s, base.omega_min_rad_s, base.omega_max_rad_s);
  double amp = 0.0;
  int n = 0;
  for (const Trial& t : train.trials)
    for (Leg leg : kAllLegs) {
      const auto col = t.angles_rad.col(channel(leg, Joint::Hip));
      amp += 0.5 * (col.maxCoeff() - col.minCoeff());
      ++n;
    }
  if (n == 0) throw std::invalid_argument("peers: no training trials");
  base.alpha1_init_rad = amp / n;  // half the mean hip range: the fundamental's amplitude

  double best = HUGE_VAL;
  for (double nu : cfg.nu_grid)
    for (double eta : cfg.eta_grid) {
      OscillatorConfig oc = base;
      oc.nu = nu;
      oc.eta = eta;
      const double rmse = fit_oscillator(train, oc, stride_s);
      if (std::isfinite(rmse) && rmse < best) {
        best = rmse;
        out.oscillator = oc;
      }
    }
  if (!std::isfinite(best)) throw std::invalid_argument("peers: no true IC after the warm-up in the training trials");
  out.oscillator_train_phase_rmse_pct = best;
  out.oscillator.sensed_ic = sensed[static_cast<std::size_t>(GaitEvent::IC)];
  return out;
}

}  // namespace gaitcast::validation

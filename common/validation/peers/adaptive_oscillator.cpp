#include "validation/peers/adaptive_oscillator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gaitcast::validation {

namespace {
constexpr double kTwoPi = 2.0 * kPi;
double frac(double x) { return x - std::floor(x); }
}  // namespace

void validate(const OscillatorConfig& c) {
  auto bad = [](const std::string& key, double v, const char* allowed) {
    throw std::invalid_argument("adaptive_oscillator: " + key + " = " + std::to_string(v) + " is invalid (allowed: " +
                                allowed + ")");
  };
  if (c.oscillators < 1 || c.oscillators > 12) bad("oscillators", c.oscillators, "1..12");
  if (!(c.nu > 0.0 && c.nu <= 1000.0)) bad("nu", c.nu, "(0, 1000]");
  if (!(c.eta > 0.0 && c.eta <= 1000.0)) bad("eta", c.eta, "(0, 1000]");
  if (!(c.omega_min_rad_s > 0.0 && c.omega_min_rad_s < c.omega_max_rad_s)) bad("omega_min_rad_s", c.omega_min_rad_s, "(0, omega_max)");
  if (!(c.omega0_rad_s >= c.omega_min_rad_s && c.omega0_rad_s <= c.omega_max_rad_s))
    bad("omega0_rad_s", c.omega0_rad_s, "[omega_min, omega_max]");
  if (!(c.omega_hold_s >= 0.0 && c.omega_hold_s <= 10.0)) bad("omega_hold_s", c.omega_hold_s, "[0, 10]");
  if (!(c.min_amplitude_rad > 0.0)) bad("min_amplitude_rad", c.min_amplitude_rad, "> 0");
  if (!std::isfinite(c.alpha1_init_rad)) bad("alpha1_init_rad", c.alpha1_init_rad, "finite");
  if (!std::isfinite(c.ic_phase_offset)) bad("ic_phase_offset", c.ic_phase_offset, "finite");
  for (GaitEvent ev : kModelledEvents) {
    const double s = c.mean_event_phase[static_cast<std::size_t>(ev)];
    if (!(s > 0.0 && s < 1.0)) bad(std::string("mean_event_phase[") + to_string(ev) + "]", s, "(0, 1)");
  }
}

OscillatorPool::OscillatorPool(const OscillatorConfig& cfg)
    : cfg_(cfg), phi_(static_cast<std::size_t>(cfg.oscillators)), alpha_(static_cast<std::size_t>(cfg.oscillators)) {
  reset(0.0);
}

void OscillatorPool::reset(double theta) {
  std::fill(phi_.begin(), phi_.end(), 0.0);
  std::fill(alpha_.begin(), alpha_.end(), 0.0);
  alpha_[0] = cfg_.alpha1_init_rad;
  alpha0_ = theta;
  omega_ = cfg_.omega0_rad_s;
}

double OscillatorPool::estimate() const {
  double y = alpha0_;
  for (std::size_t i = 0; i < phi_.size(); ++i) y += alpha_[i] * std::sin(phi_[i]);
  return y;
}

void OscillatorPool::step(double dt_s, double theta, bool adapt_omega) {
  const double F = theta - estimate();
  double sum_alpha = 0.0;
  for (double a : alpha_) sum_alpha += a;
  // G22: Σα floored so the coupling stays bounded while the amplitudes are still being learned.
  const double g = F / std::max(sum_alpha, cfg_.min_amplitude_rad);
  const double dphi1 = cfg_.nu * g * std::cos(phi_[0]);  // Ronsse 2011: ν_ω = ν_φ = ν
  for (std::size_t i = 0; i < phi_.size(); ++i) {
    const double s = std::sin(phi_[i]), c = std::cos(phi_[i]);
    phi_[i] += dt_s * (static_cast<double>(i + 1) * omega_ + cfg_.nu * g * c);
    alpha_[i] += dt_s * cfg_.eta * F * s;
  }
  alpha0_ += dt_s * cfg_.eta * F;
  if (adapt_omega) omega_ = std::clamp(omega_ + dt_s * dphi1, cfg_.omega_min_rad_s, cfg_.omega_max_rad_s);
}

AdaptiveOscillatorPeer::AdaptiveOscillatorPeer(const OscillatorConfig& cfg)
    : cfg_(cfg), pools_{OscillatorPool((validate(cfg), cfg)), OscillatorPool(cfg)} {
  offset_.fill(cfg_.ic_phase_offset);
}

void AdaptiveOscillatorPeer::on_sample(double t_s, const Vector6& angles_rad) {
  const bool first = !started_;
  if (started_ && !(t_s > t_last_)) {
    ++rejected_;  // time not increasing: not integrated
    return;
  }
  for (Leg leg : kAllLegs) {
    const double hip = angles_rad(channel(leg, Joint::Hip));
    if (!std::isfinite(hip)) continue;  // a dropped channel: the oscillator keeps running
    OscillatorPool& p = pools_[static_cast<std::size_t>(leg)];
    // G22: ω held for the first stride while α and φ settle; adapting it from the first sample
    // let the start-up misfit drag ω onto a subharmonic (measured on synthetic walks).
    if (first) p.reset(hip);
    else p.step(t_s - t_last_, hip, t_s - t_first_ >= cfg_.omega_hold_s);
  }
  if (first) t_first_ = t_s;
  started_ = true;
  t_last_ = t_s;
}

void AdaptiveOscillatorPeer::on_sensed_event(const EventObservation& ev) {
  if (!cfg_.sensed_ic || ev.event != GaitEvent::IC || !std::isfinite(ev.t_s) || !started_ || ev.t_s > t_last_ + 1e-9) {
    ++rejected_;
    return;
  }
  // Yan et al. 2017: the phase at the sensed IC is the offset; the oscillator phase at the
  // event's time is extrapolated back from now with ω (the event arrives after it happened).
  const auto l = static_cast<std::size_t>(ev.leg);
  offset_[l] = frac(raw_phase(ev.leg) - pools_[l].omega() * (t_last_ - ev.t_s) / kTwoPi);
}

bool AdaptiveOscillatorPeer::predict(double t_s, PeerPrediction& out) const {
  if (!started_) return false;
  for (Leg leg : kAllLegs) {
    const auto l = static_cast<std::size_t>(leg);
    const double w = pools_[l].omega();
    const double p = frac(raw_phase(leg) + w * (t_s - t_last_) / kTwoPi - offset_[l]);
    const double T = kTwoPi / w;
    out.phase[l] = p;
    for (GaitEvent ev : kAllEvents) {
      const auto k = static_cast<std::size_t>(ev);
      // Last occurrence of s̄_E before now in phase, then the same grace rule as the timer (G23).
      const double t_last_ev = t_s - frac(p - cfg_.mean_event_phase[k]) * T;
      out.next_event_s[l][k] = next_occurrence_s(t_last_ev, T, t_s, kPeerGrace);
    }
  }
  return true;
}

}  // namespace gaitcast::validation

#pragma once
/// @file adaptive_oscillator.hpp
/// @brief Phase from the hip angle with a pool of adaptive-frequency oscillators (Ronsse et al.
/// 2011, Yan et al. 2017; docs/method.md G22): each leg's hip angle is learned as a Fourier
/// series whose fundamental phase φ₁ is the gait phase up to a constant offset.
///
///   θ̂ = α₀ + Σᵢ αᵢ sin φᵢ,  F = θ − θ̂
///   φ̇ᵢ = i·ω + ν·F/Σα·cos φᵢ,  ω̇ = ν·F/Σα·cos φ₁,  α̇₀ = η·F,  α̇ᵢ = η·F·sin φᵢ
///
/// integrated (explicit Euler) at the sample rate. Phase = frac(φ₁/2π − offset); the offset is
/// the mean phase at IC on the training folds, or, when IC is sensed, the phase observed at the
/// last sensed IC. Events at the fold model's mean timings s̄_E; time to event from ω.

#include <vector>

#include "validation/peers/peer_baseline.hpp"
#include "vocabulary/gait_types.hpp"

namespace gaitcast::validation {

struct OscillatorConfig {
  int oscillators = 5;          ///< M (3..7 typical)
  double nu = 10.0;             ///< ν_φ = ν_ω, coupling gain (tuned on the training folds)
  double eta = 2.0;             ///< η, learning rate of the amplitudes, 1/s (tuned likewise)
  double omega0_rad_s = 2.0 * kPi / 1.1;  ///< initial ω: the training mean stride
  double alpha1_init_rad = 0.3; ///< initial α₁ (the rest start at 0), rad
  double omega_min_rad_s = 2.0 * kPi / 4.0;  ///< ω kept in [min, max] (G22)
  double omega_max_rad_s = 2.0 * kPi / 0.4;
  double omega_hold_s = 1.1;        ///< ω frozen this long after the first sample (G22): one mean stride
  double min_amplitude_rad = 0.02;  ///< floor of Σα in the coupling terms (G22), rad
  double ic_phase_offset = 0.0;     ///< mean φ₁/2π at IC on the training folds, cycles
  bool sensed_ic = false;           ///< correct the offset at each sensed IC
  std::array<double, kEvents> mean_event_phase{};  ///< s̄_E (IC: 0), from the fold model
};
/// Throws std::invalid_argument naming the field.
void validate(const OscillatorConfig& cfg);

/// One pool on one signal.
class OscillatorPool {
 public:
  explicit OscillatorPool(const OscillatorConfig& cfg);
  /// One explicit Euler step; ω adapts only when `adapt_omega`.
  void step(double dt_s, double theta, bool adapt_omega = true);
  /// Starts at θ (α₀ = θ) with φ = 0, ω = ω₀.
  void reset(double theta);
  double phi1() const { return phi_[0]; }  ///< unwrapped fundamental phase, rad
  double omega() const { return omega_; }  ///< rad/s
  double estimate() const;                 ///< θ̂

 private:
  OscillatorConfig cfg_;
  std::vector<double> phi_, alpha_;
  double alpha0_ = 0.0, omega_ = 0.0;
};

class AdaptiveOscillatorPeer final : public PeerBaseline {
 public:
  explicit AdaptiveOscillatorPeer(const OscillatorConfig& cfg);
  std::string name() const override { return "adaptive_oscillator"; }
  void on_sample(double t_s, const Vector6& angles_rad) override;
  void on_sensed_event(const EventObservation& ev) override;
  bool predict(double t_s, PeerPrediction& out) const override;
  std::int64_t events_rejected() const override { return rejected_; }
  /// Uncorrected φ₁/2π of `leg` (cycles, unwrapped) and ω; for learning the offset.
  double raw_phase(Leg leg) const { return pools_[static_cast<std::size_t>(leg)].phi1() / (2.0 * kPi); }
  double omega(Leg leg) const { return pools_[static_cast<std::size_t>(leg)].omega(); }

 private:
  OscillatorConfig cfg_;
  std::array<OscillatorPool, kLegs> pools_;
  std::array<double, kLegs> offset_{};
  double t_last_ = 0.0, t_first_ = 0.0;
  bool started_ = false;
  std::int64_t rejected_ = 0;
};

}  // namespace gaitcast::validation

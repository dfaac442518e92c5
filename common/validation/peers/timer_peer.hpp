#pragma once
/// @file timer_peer.hpp
/// @brief The exoskeleton controllers' usual practice (docs/method.md G21): time the next event
/// from the last one and the mean of the last strides.
///
/// Per leg: stride T̄ = mean of the last `strides_mean` IC→IC durations of that leg; next E =
/// last E + T̄ for a sensed E, last IC + s̄_E·T̄ otherwise (s̄_E: the fold model's mean event
/// timing, eq. 35 with x* = 0), both advanced by whole strides past the grace (G23); phase =
/// (t − last IC)/T̄ clipped to [0, 1). ICs come from a foot sensor when IC is sensed, else from
/// the hip flexion peak + a fixed offset learned on the training folds. No prediction until each
/// leg has `min_strides` strides.

#include <deque>

#include "validation/peers/hip_peak_detector.hpp"
#include "validation/peers/peer_baseline.hpp"

namespace gaitcast::validation {

struct TimerConfig {
  std::array<bool, kEvents> sensed{};       ///< events delivered by on_sensed_event (others ignored)
  double ic_offset_s = 0.0;                 ///< IC − hip flexion peak, learned (kinematic ICs only)
  HipPeakDetectorConfig detector;
  std::array<double, kEvents> mean_event_phase{};  ///< s̄_E (IC: 0), from the fold model
  int strides_mean = 3;                     ///< strides averaged for T̄
  int min_strides = 2;                      ///< strides per leg before the first prediction
};
/// Throws std::invalid_argument naming the field.
void validate(const TimerConfig& cfg);

class TimerPeer final : public PeerBaseline {
 public:
  explicit TimerPeer(const TimerConfig& cfg);
  std::string name() const override { return "timer"; }
  void on_sample(double t_s, const Vector6& angles_rad) override;
  void on_sensed_event(const EventObservation& ev) override;
  bool predict(double t_s, PeerPrediction& out) const override;
  std::int64_t events_rejected() const override { return rejected_; }
  /// Mean of the last strides of `leg`, s; NaN before the first stride.
  double mean_stride_s(Leg leg) const;

 private:
  struct LegState {
    std::deque<double> ic;                 ///< last strides_mean + 1 IC times
    std::array<double, kEvents> last{};    ///< last sensed time per event (NaN = none)
    HipPeakDetector detector;
    double pending_ic_s = 0.0;             ///< kinematic IC estimate not yet reached
    bool pending = false;
    int strides = 0;
  };
  void add_ic(LegState& s, double t_ic);

  TimerConfig cfg_;
  std::array<LegState, kLegs> legs_;
  std::int64_t rejected_ = 0;
};

}  // namespace gaitcast::validation

#pragma once
/// @file peer_baseline.hpp
/// @brief What exoskeleton controllers use instead of gaitcast (docs/method.md G21–G23,
/// /work/shared/docs/peer-baselines.md): methods that see the same joint angles and the same
/// sensed events at the same instants, so `gaitcast validate` can score them with its own code.
///
/// Call order (one thread, strictly causal): for every sample, first on_sensed_event() for each
/// sensed event whose arrival time is <= the sample's time, then on_sample(), then predict().

#include <array>
#include <cstdint>
#include <string>

#include "estimation/estimator.hpp"
#include "vocabulary/gait_types.hpp"
#include "estimation/measurement_model.hpp"

namespace gaitcast::validation {

/// A peer's output at one instant: phase in [0, 1) per leg and the absolute time of the next
/// IC, FF, HO, TO per leg (NaN where the peer has no value).
struct PeerPrediction {
  std::array<double, kLegs> phase{};
  std::array<std::array<double, kEvents>, kLegs> next_event_s{};
};

class PeerBaseline {
 public:
  virtual ~PeerBaseline() = default;
  /// The name under which it is reported (`peers.<name>` in metrics.json).
  virtual std::string name() const = 0;
  /// One sample of the six recorded angles (rad, eq. 27 order) at t_s; t_s strictly increasing.
  virtual void on_sample(double t_s, const Vector6& angles_rad) = 0;
  /// A sensed event (time of the event, leg, type), delivered at its arrival time.
  virtual void on_sensed_event(const EventObservation& ev) = 0;
  /// Fills `out` for time t_s (the last sample's time); false while it has no prediction.
  virtual bool predict(double t_s, PeerPrediction& out) const = 0;
  /// Sensed events refused (not sensed by this configuration, out of order, non-finite).
  virtual std::int64_t events_rejected() const { return 0; }
};

/// Smallest t_last + k·period (k >= 1) not earlier than t_now − grace·period: an event overdue
/// by less than the grace is reported as just overdue, as gaitcast's `grace` rule does (G23).
double next_occurrence_s(double t_last_s, double period_s, double t_now_s, double grace);

/// Grace fraction shared by the peers; the same 0.1 cycle as PredictorConfig::grace (G23).
constexpr double kPeerGrace = 0.1;

}  // namespace gaitcast::validation

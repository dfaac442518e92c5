#pragma once
/// @file predictor.hpp
/// @brief The online prediction phase (paper §IV-C): future joint angles, velocities,
/// accelerations and jerks (eq. 31–34 with the analytic Fourier derivatives and integral) and
/// the time to the next IC, FF, HO and TO of each leg (eq. 35–36), each with a standard
/// deviation from the linearized state covariance.
///
/// With s(t) = s + v (t - t_now) and f_j(s) = H_j(s) x* + b_j(s):
///   velocity      v f_j(s(t))                              (eq. 28–29)
///   acceleration  v^2 f_j'(s(t)),  jerk v^3 f_j''(s(t))     (d/dt = v d/ds)
///   angle         q_j(t_now) + F_j(s(t)) - F_j(s_now)       (F = antiderivative; v cancels)
/// Standard deviations: sigma_g^2 = grad g P grad g^T, plus the model's own noise where it is
/// defined: v^2 sigma^2 for velocities (eq. 28), sigma^2 v h / d for angles (the PPCA residual,
/// correlated over one of d points, integrated over the horizon h), sigma^2 / w_ev^2 / v^2 for
/// event times (eq. 14). Accelerations and jerks carry the state part only. All variances are
/// multiplied by the estimate's variance_scale (>= 1, the NIS baseline; see gait_estimate.hpp).

#include <array>

#include "estimation/gait_estimate.hpp"
#include "model/gait_model.hpp"
#include "estimation/measurement_model.hpp"

namespace gaitcast {

/// How the time to the next event is decided from the phase (paper eq. 36 and discussion).
enum class EventRule : std::uint8_t {
  /// eq. (36): as soon as the model phase passes s_ev the next event is a full cycle ahead.
  /// When the model places the event slightly early, a real event still 0.2 s away is then
  /// predicted ~1 s late: the paper's HO outliers.
  NextCycle = 0,
  /// G7: an event whose model phase passed less than `grace` of a cycle ago is reported as just
  /// overdue (negative time to event) instead of a cycle ahead; beyond the grace it is the next
  /// cycle's event. Bounded error when the model's event timing is early, at the cost of
  /// reporting a genuinely passed event as "just passed" for grace * T seconds.
  Grace = 1,
};
const char* to_string(EventRule r);
EventRule parse_event_rule(const std::string& text);  ///< "next-cycle" / "grace"

struct PredictorConfig {
  EventRule rule = EventRule::Grace;
  double grace = 0.1;  ///< cycles, for EventRule::Grace; [0, 0.5)
};

struct SignalPrediction {
  double value = 0.0;
  double std = 0.0;
};

/// One joint channel at one horizon (rad, rad/s, rad/s^2, rad/s^3).
struct JointPrediction {
  SignalPrediction angle, velocity, acceleration, jerk;
};

struct HorizonPrediction {
  double horizon_s = 0.0;  ///< time after the estimate's t_s
  std::array<JointPrediction, kChannels> channel{};
};

struct EventTiming {
  bool available = false;   ///< false when the model lacks this event
  double time_to_s = 0.0;   ///< from the estimate's t_s; negative = overdue (Grace rule)
  double std_s = 0.0;
  double at_s = 0.0;        ///< absolute time t_s + time_to_s
  double phase = 0.0;       ///< model phase s_ev of the event (eq. 35)
};

/// legs[leg][event], events in GaitEvent order (IC, FF, HO, TO).
struct EventPrediction {
  std::array<std::array<EventTiming, kEvents>, kLegs> legs{};
};

class Predictor {
 public:
  /// Throws std::invalid_argument on a bad config.
  Predictor(const GaitModel& model, const PredictorConfig& cfg = {});
  const PredictorConfig& config() const { return cfg_; }

  /// Trajectory at estimate.t_s + horizon_s. `angle_now` is the measured (or filtered) angle
  /// at estimate.t_s, the integration constant. No allocation.
  void predict(const GaitEstimate& est, const Vector6& angle_now, double horizon_s, HorizonPrediction& out) const;
  /// The angles of predict() alone (the same values and standard deviations), without the
  /// derivatives: a trajectory drawn at many horizons (G52) costs a quarter of the work.
  void predict_angles(const GaitEstimate& est, const Vector6& angle_now, double horizon_s,
                      std::array<SignalPrediction, kChannels>& out) const;

  /// Time to the next IC/FF/HO/TO for both legs, under the configured rule (or `rule`).
  void predict_events(const GaitEstimate& est, EventPrediction& out) const;
  void predict_events(const GaitEstimate& est, EventRule rule, EventPrediction& out) const;

 private:
  double quad(const GaitEstimate& est, const double* g) const;
  /// Channel (leg, j)'s angle at s_now + v h, eq. (31)-(34): `fut` and `now` hold the basis
  /// orders -1 and 0 in their first two rows; `g` is the gradient workspace (64 + 3 entries).
  SignalPrediction angle(const GaitEstimate& est, double angle_now, int leg, int j, double h,
                         const Eigen::Map<Eigen::MatrixXd>& fut, const Eigen::Map<Eigen::MatrixXd>& now,
                         const MeasurementModel::Projection& proj, double* g) const;

  const GaitModel& model_;
  MeasurementModel mm_;
  PredictorConfig cfg_;
};

}  // namespace gaitcast

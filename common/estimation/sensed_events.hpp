#pragma once
/// @file sensed_events.hpp
/// @brief Gait events measured by foot sensors (foot switches, insoles, force sensors) as
/// estimator measurements (paper §VI): the checks every sensed event passes before it is used
/// (docs/method.md G8) and the subject's own event timings learned from them (G9).

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "vocabulary/gait_types.hpp"

namespace gaitcast {

/// A sensed gait event, stamped on the same clock as the joint samples.
struct EventObservation {
  double t_s = 0.0;
  Leg leg = Leg::Left;
  GaitEvent event = GaitEvent::IC;
  double confidence = 1.0;  ///< (0, 1]: the measurement variance is divided by it
};

/// What happened to a sensed event; every outcome is counted.
enum class EventVerdict : std::uint8_t {
  Accepted = 0,
  NotTracking = 1,   ///< the estimator is not locked on (start-up); nothing to correct
  Unsupported = 2,   ///< the model has no timing for this event
  NonFinite = 3,     ///< stamp or confidence NaN/Inf
  Late = 4,          ///< stamped more than max_age_s before the newest sample
  Duplicate = 5,     ///< within duplicate_s of the last event of that leg and kind
  OutOfOrder = 6,    ///< older than the last event of that leg and kind
  Implausible = 7,   ///< too soon after the last of its kind, stamped ahead of the samples, or bad confidence
  Inconsistent = 8,  ///< outside the innovation gate: a false event (G8)
};
constexpr int kEventVerdicts = 9;
const char* to_string(EventVerdict v);  ///< "accepted", "not_tracking", ...

/// What the foot sensor alone says about one leg's coming events (docs/method.md G11).
struct SensedTiming {
  std::array<double, kEvents> last_s{kNoTime, kNoTime, kNoTime, kNoTime};  ///< last used stamp per kind
  double stride_s = kNoTime;      ///< mean of the last (up to 3) sensed IC-to-IC intervals
  double stride_std_s = kNoTime;  ///< their spread over the last (up to 5), floored
  /// G13: mean and spread of (model forecast made ~kForecastLeadS ahead) - (sensed time), per
  /// kind; NaN until kForecastMinErrors such errors are known.
  std::array<double, kEvents> forecast_bias_s{kNoTime, kNoTime, kNoTime, kNoTime};
  std::array<double, kEvents> forecast_sd_s{kNoTime, kNoTime, kNoTime, kNoTime};
  /// G16: last reported stamp per kind, used or not (refused by the gate, before lock-on).
  std::array<double, kEvents> reported_s{kNoTime, kNoTime, kNoTime, kNoTime};
  /// G16: kinds this subject's sensor reports (configured, or reported on either leg).
  std::array<bool, kEvents> reports{};
  static constexpr double kNoTime = std::numeric_limits<double>::quiet_NaN();
};
constexpr double kForecastLeadS = 0.2;  ///< G13: the lead at which forecasts are checked (Fig. 6's)
constexpr int kForecastMinErrors = 3;
/// G15: this many gated-out events of one leg and kind in a row that agree with each other are
/// the sensor's own definition of that event, not false events.
constexpr int kDefinitionEvents = 3;

/// Checks and timing adaptation of sensed events (docs/method.md G8, G9).
struct SensedEventConfig {
  double max_age_s = 0.3;      ///< older than this behind the newest sample: Late
  double max_lead_s = 0.05;    ///< stamped further ahead of the newest sample: Implausible
  double duplicate_s = 0.03;   ///< same leg and kind closer than this: Duplicate
  double min_interval = 0.5;   ///< cycles; same leg and kind sooner than this: Implausible
  double gate_sigmas = 4.0;    ///< innovation gate in standard deviations (G8)
  double gate_min_cycles = 0.1;   ///< ... but never tighter than this (a new lab's event definition)
  double stride_cv = 0.03;     ///< G8: stride-to-stride variation of the stride frequency
  double timing_rate = 0.2;    ///< G9: weight of each sensed event in its timing offset
  double timing_max_cycles = 0.12;  ///< G9: bound of the adapted timing offsets
  /// G13: the sensor's own timing precision (sd, s; a foot switch sampled at 100-200 Hz with
  /// debounce), part of every observed forecast error but not of the model's.
  double sensor_sd_s = 0.005;
  /// G16: kinds the deployed sensor reports, known before its first report of them (an insole:
  /// all four). A kind reported on either leg is added on its own.
  std::array<bool, kEvents> reports{};
};
/// Throws std::invalid_argument naming the field.
void validate(const SensedEventConfig& cfg);

/// Per-subject bookkeeping of sensed events. Offsets: [leg][IC, FF, HO, TO], cycles, added to
/// the model's event phase s_ev (0 for IC, eq. 35) by the estimator and the predictor (G9).
class SensedEventTracker {
 public:
  using Offsets = std::array<std::array<double, kEvents>, kLegs>;
  explicit SensedEventTracker(const SensedEventConfig& cfg) : cfg_(cfg) { reset(); }

  /// Order, duplicate and plausibility checks (G8) against the newest sample time and the
  /// current stride frequency v (Hz). Accepted means "may be gated and used".
  EventVerdict screen(const EventObservation& ev, double newest_t_s, double v) const;
  /// Records a used event. `residual` is the leg's estimated phase at the event minus the model's
  /// s_ev, wrapped into [-0.5, 0.5): the leg's offset of that kind moves toward it (G9).
  /// `v` (Hz) is the current stride frequency: an IC-to-IC interval far from 1/v (a missed or
  /// false IC in between) is not a stride duration (G11).
  void accept(const EventObservation& ev, double residual, double v = 0.0);
  /// An event the innovation gate refused (G8), with its residual as in accept(). When the last
  /// kDefinitionEvents refused FF (or HO) events, of either leg and with none of that kind used
  /// in between, lie within gate_min_cycles / 2 of their mean, the kind is re-based there on both
  /// legs and true is returned (G15: the sensor defines this event elsewhere in the stride than
  /// the training lab; one sensor, one definition for both feet).
  bool refuse(const EventObservation& ev, double residual);
  void count(EventVerdict v) { ++counts_[static_cast<int>(v)]; }
  /// G17: a report that came before lock-on (counted NotTracking) is kept, the newest kHeld, until
  /// lock-on, when the estimator fuses those its start-up buffer explains (fused_at_lock_on()).
  void hold(const EventObservation& ev);
  static constexpr std::size_t kHeld = 8;
  /// A copy of the held reports (no allocation: lock-on is on the real-time step path).
  struct HeldReports {
    std::array<EventObservation, kHeld> reports{};
    std::size_t n = 0;
    const EventObservation* begin() const { return reports.data(); }
    const EventObservation* end() const { return reports.data() + n; }
  };
  /// The held reports in arrival order; clears them.
  HeldReports take_held();
  void count_fused_at_lock_on() { ++fused_at_lock_on_; }
  std::uint64_t fused_at_lock_on() const { return fused_at_lock_on_; }
  /// G16: the sensor reported this event (used, refused by the gate, or before lock-on): it
  /// happened, whatever the estimator made of it. Stale, early or out-of-order stamps are ignored.
  void note_report(const EventObservation& ev, double newest_t_s);
  /// Events behind the leg's offset of this kind (G9; a personal model's prior counts, G42).
  int timing_events(Leg leg, GaitEvent ev) const {
    return offset_events_[static_cast<std::size_t>(leg)][static_cast<std::size_t>(ev)];
  }
  /// True once an event of this leg and kind has been used.
  bool has_sensed(Leg leg, GaitEvent ev) const {
    return offset_events_[static_cast<std::size_t>(leg)][static_cast<std::size_t>(ev)] > 0;
  }
  /// G13: the model forecasts the next event of this kind `time_to_s` after t_s; the one made
  /// nearest kForecastLeadS ahead is kept and scored when the event is sensed.
  void note_forecast(Leg leg, GaitEvent ev, double t_s, double time_to_s);

  double offset(Leg leg, GaitEvent ev) const;
  /// G15: true once refuse() re-based this leg and kind: the sensor's event is not the model's.
  bool redefined(Leg leg, GaitEvent ev) const {
    return redefined_[static_cast<std::size_t>(leg)][static_cast<std::size_t>(ev)];
  }
  /// The sensor-only timing of a leg (G11).
  SensedTiming timing(Leg leg) const;
  /// Stamp of the last used event of that leg and kind; NaN when none.
  double last_time(Leg leg, GaitEvent ev) const {
    return last_t_[static_cast<std::size_t>(leg)][static_cast<std::size_t>(ev)];
  }
  /// The learned offsets; a kind never sensed (FF, HO with an IC,TO sensor) follows the stance
  /// from the sensed IC and TO offsets in proportion to its model phase (G9). `model_phase` is
  /// the model's mean s_ev per kind (IC = 0).
  Offsets offsets(const std::array<double, kEvents>& model_phase) const;
  /// Events used: accepted when they came, or held and fused at lock-on (G17).
  std::uint64_t used() const { return counts_[0] + fused_at_lock_on_; }
  std::uint64_t counted(EventVerdict v) const { return counts_[static_cast<int>(v)]; }
  /// G42: a personal model's timing, where reset() starts the offsets (and G9's bound is
  /// centred) instead of at zero; its event counts weigh it against the first online events.
  void set_prior(const Offsets& offset, const std::array<std::array<int, kEvents>, kLegs>& events);
  /// A new subject: forgets history, offsets and counts (back to the prior, G42).
  void reset();
  /// A re-initialization of the same subject: forgets the event history, keeps the offsets.
  void restart();

 private:
  SensedEventConfig cfg_;
  std::array<std::array<double, kEvents>, kLegs> last_t_{};  // NaN = none yet
  std::array<std::array<double, kEvents>, kLegs> reported_t_{};  // G16; NaN = none yet
  std::array<bool, kEvents> reports_{};  // G16
  std::array<EventObservation, kHeld> held_{};  // G17, the newest held_n_
  std::size_t held_n_ = 0;
  std::uint64_t fused_at_lock_on_ = 0;
  Offsets offset_{};
  Offsets definition_{};  // G15: the centre of each offset's G9 bound (0 unless re-based)
  std::array<std::array<bool, kEvents>, kLegs> redefined_{};
  // G15, both feet pooled (one sensor, one definition): residuals, oldest first, and how many
  // in a row since the last used one of that kind.
  std::array<std::array<double, kDefinitionEvents>, kEvents> refused_{};
  std::array<int, kEvents> refused_n_{};
  std::array<std::array<int, kEvents>, kLegs> offset_events_{};  // events behind each offset
  Offsets prior_offset_{};                                         // G42
  std::array<std::array<int, kEvents>, kLegs> prior_events_{};
  static constexpr int kIntervals = 5;
  std::array<std::array<double, kIntervals>, kLegs> interval_{};  // ring of IC-to-IC intervals, newest at count-1
  std::array<int, kLegs> intervals_{};
  std::array<std::uint64_t, kEventVerdicts> counts_{};
  struct Forecast {
    double at_s = std::numeric_limits<double>::quiet_NaN(), lead_s = 0.0;
  };
  struct ForecastErrors {
    double mean = 0.0, mean_sq = 0.0;
    int n = 0;
  };
  std::array<std::array<Forecast, kEvents>, kLegs> forecast_{};
  std::array<std::array<ForecastErrors, kEvents>, kLegs> forecast_err_{};
};

}  // namespace gaitcast

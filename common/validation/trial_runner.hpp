#pragma once
/// @file trial_runner.hpp
/// @brief Streams one recorded trial through the estimator as an online system would see it
/// (paper §IV-B/C) and scores every prediction against the recording (paper §V).
///
/// Per sample: velocity in (causal differentiator by default) -> GaitEstimator::step() (timed)
/// -> if locked: predictions at 10/50/100 % of the estimated stride time ahead (Table III),
/// phase error, and the event predictions of every rule, kept per instant so each true event
/// can be scored from the last estimate at or before 0.2 s before it (Fig. 6).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "data/event_sensor_sim.hpp"
#include "estimation/estimator.hpp"
#include "estimation/predictor.hpp"
#include "validation/metrics.hpp"
#include "validation/trial_truth.hpp"

namespace gaitcast::validation {

/// Where the estimator's velocities come from.
enum class InputMode : std::uint8_t {
  /// What an online system has: CausalDifferentiator6 on the recorded angles, each velocity
  /// stamped at t - group_delay_s() (the filter's lag is known, so the estimate refers to the
  /// time the velocity describes).
  Causal = 0,
  /// The zero-lag (filtfilt) kinematics velocity at t: closer to the paper's offline-smoothed
  /// velocities (Kalman smoother), but it uses the future, so no real-time system has it.
  ZeroLag = 1,
};
const char* to_string(InputMode m);           ///< "causal", "zero-lag"
InputMode parse_input_mode(const std::string& text);  ///< throws std::invalid_argument

struct TrialRunConfig {
  EstimatorConfig estimator;   ///< Table II defaults; sample_time_s stays 0.01 at any rate
  PredictorConfig predictor;   ///< rule = the default rule ("events" in metrics.json)
  InputMode input = InputMode::Causal;
  /// Simulated foot sensor from the trial's events (disabled by default): each report is given
  /// to the estimator before the first sample recorded at or after its arrival (causal).
  EventSensorConfig event_sensor;
  double diff_cutoff_hz = 15.0;  ///< CausalDifferentiator6 cutoff, Hz
  FilterConfig filter;           ///< "measured" signals: the training filter
  bool record_instants = false;  ///< keep InstantRecords (instants.csv, Figs. 4-5)
  bool record_snapshots = false; ///< keep Fig. 4 snapshots (whole next stride of knee_l velocity)
  double snapshot_every_s = 0.75;///< time between snapshots, s
  int snapshot_points = 41;      ///< points per snapshot over one estimated stride
  /// > 0: instants before the trial's start + calibration_walk_s, and events whose 0.2 s query lies
  /// before it, are not scored (counted in `excluded`); the estimator still runs from the start.
  double calibration_walk_s = 0.0;
};

/// One estimator output, for instants.csv (Fig. 4 tracks, Fig. 5). NaN where undefined.
struct InstantRecord {
  std::int32_t trial = -1;
  double t_s = 0;
  EstimatorMode mode = EstimatorMode::WaitingForData;
  bool warmup = false;
  double v = 0, s_l = 0, s_r = 0;  ///< state (s unwrapped); NaN when not locked
  double true_phase[kLegs]{};      ///< interpolated between true ICs
  double ttic_pred[kRules][kLegs]{};  ///< predicted time to the next IC, by rule
  double ttic_std[kLegs]{};           ///< its standard deviation
  double ttic_true[kLegs]{};
  double knee_meas_now = 0;  ///< measured knee_l velocity at t_s (Fig. 4's measured curve)
  /// knee_l velocity at the three horizons: target time, predicted, std, measured.
  double knee_target[kHorizons]{}, knee_pred[kHorizons]{}, knee_std[kHorizons]{}, knee_meas[kHorizons]{};
};

/// Fig. 4: the whole predicted next stride of knee_l velocity, made at t_pred_s.
struct SnapshotPoint {
  std::int32_t trial = -1;
  double t_pred_s = 0, t_target_s = 0, predicted = 0, std = 0, measured = 0;
};

struct TrialRun {
  ModelRun run;
  std::vector<InstantRecord> instants;
  std::vector<SnapshotPoint> snapshots;
  double warmup_end_s = 0;
  double input_delay_s = 0;  ///< stamp offset of the velocities (group delay; 0 for zero-lag)
  SubjectTiming timing;      ///< the estimator's G9 offsets at the end, kinds with events only (G42)
};

/// Runs `model` over the trial of `truth`. `trial_index` tags records for the CSVs. Throws
/// std::invalid_argument on a bad config.
TrialRun run_trial(const TrialTruth& truth, int trial_index, const std::shared_ptr<const GaitModel>& model,
                   const TrialRunConfig& cfg);

}  // namespace gaitcast::validation

#pragma once
/// @file scoring.hpp
/// @brief Scoring one instant's predictions against a trial (Table III, phase, Fig. 6), apart
/// from the estimator so it can be checked on constructed cases (a perfect predictor scores
/// zero error and full coverage; a constant lag gives that lag as the event bias).

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "estimation/predictor.hpp"
#include "validation/metrics.hpp"
#include "validation/trial_truth.hpp"

namespace gaitcast::validation {

using Excluded = std::map<std::string, std::int64_t>;
/// Fills the prediction `horizon_s` after the instant being scored.
using HorizonPredictFn = std::function<void(double horizon_s, HorizonPrediction& out)>;

/// Per-instant knee_l outputs for instants.csv (NaN where undefined); see InstantRecord.
struct KneeTrack {
  double target[kHorizons], pred[kHorizons], std[kHorizons], meas[kHorizons];
};

/// Table III and coverage for one instant at t_s: horizons are kHorizonFractions x stride_s;
/// a horizon past the trial end is counted as `<prefix>predictions_past_trial_end_h<f>`.
/// Error in % of the signal's range in the trial, legs pooled per joint.
void score_trajectory(const TrialTruth& truth, double t_s, double stride_s, const HorizonPredictFn& predict,
                      MetricBlock& blk, Excluded& excluded, const std::string& prefix, KneeTrack* knee = nullptr);

/// Phase error of s_l, s_r against the phase between true ICs; returns the true phases.
void score_phase(const TrialTruth& truth, double t_s, double s_l, double s_r, MetricBlock& blk, Excluded& excluded,
                 const std::string& prefix, double true_phase_out[kLegs] = nullptr);

/// Event predictions of one instant, every rule (NaN where the model lacks the event).
struct EventSnapshot {
  double t_s = 0;
  bool locked = false;
  double at_s[kRules][kLegs][kEvents]{};   ///< predicted absolute event times
  double std_s[kRules][kLegs][kEvents]{};  ///< their standard deviations
};
/// Fills a snapshot from a predictor (both rules).
void snapshot_events(const Predictor& pred, const GaitEstimate& e, EventSnapshot& snap);

/// Fig. 6: every true event scored from the last snapshot with t_s <= t_event - 0.2 s (`snaps`
/// sorted by time). Events whose snapshot lies before `warmup_end_s` go to run.warmup; events the
/// model lacks, events before the first snapshot and events whose snapshot is not locked are
/// counted in run.excluded.
void score_events(const std::vector<EventMark>& events, int trial_index, const std::array<bool, kEvents>& model_has,
                  const std::vector<EventSnapshot>& snaps, double warmup_end_s, ModelRun& run);

}  // namespace gaitcast::validation

#pragma once
/// @file calibration.hpp
/// @brief Calibrated uncertainty (docs/method.md G10): factors on the predicted standard
/// deviations of angles, velocities and event times, learned by cross-validation over the
/// training subjects so that 95 % intervals cover 95 % of what happens on people the model did
/// not see. Stored in the model file and applied by the predictor.

#include <array>
#include <string>
#include <vector>

#include "data/trial_io.hpp"
#include "model/gait_model.hpp"
#include "learning/training.hpp"
#include "validation/statistics.hpp"
#include "validation/trial_runner.hpp"

namespace gaitcast::validation {

struct CalibrationConfig {
  int folds = 5;             ///< subject-grouped folds (at most one per subject); 0 = off
  double target = 0.95;      ///< coverage of the 95 % interval to aim at
  double min_factor = 0.5, max_factor = 20.0;
  std::int64_t min_samples = 30;  ///< fewer held-out predictions of a kind: filled in from the others (G14a)
  int jobs = 1;
  /// G14: when the trials come from two or more folders (data sets), the event-time factors come
  /// from folds that hold out whole folders instead of whole subjects; false: subjects only (G10).
  bool by_data_set = true;
};

struct CalibrationResult {
  UncertaintyCalibration factors;   ///< folds = 0 when skipped
  std::string skipped;              ///< why it was not done (fewer than 2 subjects, off, ...)
  Coverage angle, velocity;         ///< held-out coverage before the factors
  std::array<Coverage, kEvents> events{};  ///< held out as events_grouped_by says
  int folds_failed = 0;             ///< folds whose training failed (left out)
  std::string events_grouped_by;    ///< what the event factors' folds held out: "subject" or "data set" (G14)
  std::vector<GaitEvent> events_filled;  ///< kinds with too few held-out errors, factor filled in (G14a)
  /// G14b, with a foot sensor: the event folds' coverage with the first factors applied (n = 0 without)
  std::array<Coverage, kEvents> events_applied{};
};

/// Trains one model per fold on the other subjects, runs the fold's trials through the
/// estimator with `run` (as validate does) and picks each factor so that `target` of the
/// held-out errors fall inside 1.96 factor sigma. Throws std::invalid_argument on a bad config.
/// The event folds calibrate_uncertainty uses (data sets when there are two or more, G14;
/// subjects otherwise) run with `factors` applied to every fold's model: the held-out event
/// errors against the sigma the predictor then gives (G14b).
std::array<Coverage, kEvents> event_fold_coverage(const Dataset& data, const TrainingConfig& training,
                                                 const TrialRunConfig& run, const CalibrationConfig& cfg,
                                                 const UncertaintyCalibration& factors);

CalibrationResult calibrate_uncertainty(const Dataset& data, const TrainingConfig& training,
                                        const TrialRunConfig& run, const CalibrationConfig& cfg);

}  // namespace gaitcast::validation

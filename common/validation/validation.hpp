#pragma once
/// @file validation.hpp
/// @brief The paper's validation experiments (§V, Table I) as functions:
/// - leave-one-subject-out (LOSO): for each subject, train on all other subjects and run the
///   estimator online over every trial of the held-out subject (Table I, "without exoskeleton");
/// - fixed model: one given model run over new data (Table I, "with exoskeleton").
/// Each trial is also run with the mean-only baseline (m = 0, process noise x 0.1, Fig. 7).
/// Trials run in parallel on `jobs` threads; results are merged in trial order, so the output
/// does not depend on the number of jobs (except the measured step times).

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "data/trial_io.hpp"
#include "learning/adaptation.hpp"
#include "learning/training.hpp"
#include "validation/calibration.hpp"
#include "validation/peers/peer_validation.hpp"
#include "validation/trial_runner.hpp"

namespace gaitcast::validation {

/// Personalize: per trial, the generic model adapted (docs/method.md G40) from the trial's first
/// calibration_walk_s, scored on the rest only.
enum class Protocol : std::uint8_t { Loso = 0, FixedModel = 1, Lodo = 2, Personalize = 3 };
const char* to_string(Protocol p);  ///< "loso", "fixed-model", "lodo" (lodo.hpp), "personalize"
Protocol parse_protocol(const std::string& text);  ///< throws std::invalid_argument

struct ValidationConfig {
  TrainingConfig training;          ///< LOSO: how each fold's model is learned (Table II)
  TrialRunConfig run;               ///< estimator, predictor, input, measured-signal filter
  double baseline_q_factor = 0.1;   ///< Fig. 7: q_v, q_s, q_x of the mean-only run are scaled by it
  int jobs = 1;                     ///< worker threads; 1..64
  std::string figure_trial;         ///< trial name for Figs. 4-5; empty = the longest trial
  ProgressFn progress;              ///< called from any thread (serialized); may be empty
  /// G10: each fold's model is calibrated by cross-validation over its own training subjects
  /// (nested: the held-out subject or data set is never used). folds = 0 leaves them uncalibrated.
  CalibrationConfig calibration;
  PeerValidationConfig peers;       ///< the peer baselines (timer, adaptive oscillators), fitted on the training folds
  /// Personalize: seconds at the start of each trial that adapt the model (and are not scored;
  /// run.calibration_walk_s). Fixed model: > 0 scores the same part only, for a like-for-like generic run.
  double calibration_walk_s = 0.0;
  AdaptationConfig adaptation;      ///< personalize: the G40 update
};

/// One LOSO fold: trial indices into the dataset. Invariant: no training trial belongs to
/// `held_out` (make_loso_folds groups by Trial::subject_id, the file name up to the first '_').
struct Fold {
  std::string held_out;
  std::vector<std::size_t> train, test;
  /// Files the fold's model was trained on (its provenance), filled by run_loso.
  std::vector<std::string> training_files;
  UncertaintyCalibration calibration;  ///< of the fold's model (G10)
};

struct TrialInfo {
  std::string subject, name;
  double duration_s = 0, rate_hz = 0;
  int strides = 0;
  int fold = -1;
  double warmup_end_s = 0;
  double input_delay_s = 0;
  std::string failure;  ///< non-empty when the trial could not be evaluated (counted in excluded)
};

struct ValidationResult {
  Protocol protocol = Protocol::Loso;
  ValidationConfig config;  ///< as used (progress cleared)
  std::string model_path;   ///< fixed-model: the model file
  UncertaintyCalibration model_calibration;  ///< fixed-model / lodo: the model's factors (G10)
  std::vector<TrialInfo> trials;
  std::vector<Fold> folds;
  int subjects = 0, strides = 0;
  ModelRun latent, baseline;
  /// Data-level exclusions (trials rejected by the loader, trials that failed).
  std::map<std::string, std::int64_t> data_excluded;
  std::vector<InstantRecord> instants;   ///< latent model, every trial
  std::vector<SnapshotPoint> snapshots;  ///< latent model, the figure trial
  int figure_trial = -1;
  int latent_modes = 0;
  double wall_s = 0;
  PeerResults peers;  ///< the peer baselines, scored like the latent model
};

/// One fold per subject (sorted by id); each test set holds that subject's trials, each training
/// set everyone else's. Throws std::runtime_error with fewer than two subjects.
std::vector<Fold> make_loso_folds(const Dataset& data);
/// The trials at `indices`, with a report listing just those files.
Dataset subset(const Dataset& data, const std::vector<std::size_t>& indices);

/// `model` with the factors of calibrate_uncertainty() over `train` (G10), or unchanged when
/// cfg.calibration.folds is 0 or calibration is not possible (fewer than 2 subjects).
GaitModel calibrated(const GaitModel& model, const Dataset& train, const ValidationConfig& cfg);

/// Throw std::invalid_argument on a bad config (naming the field).
ValidationResult run_loso(const Dataset& data, const ValidationConfig& cfg);
ValidationResult run_fixed_model(const Dataset& data, std::shared_ptr<const GaitModel> model,
                                 const ValidationConfig& cfg);
/// Per trial: `generic` adapted from its first cfg.calibration_walk_s (angles and events), run over
/// the whole trial, scored after calibration; the baseline is the adapted model's mean. A trial
/// whose calibration part cannot adapt the model is counted as failed with the reason.
ValidationResult run_personalized(const Dataset& data, const GaitModel& generic, const BaseModelInfo& base,
                                  const ValidationConfig& cfg);

}  // namespace gaitcast::validation

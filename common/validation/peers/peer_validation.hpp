#pragma once
/// @file peer_validation.hpp
/// @brief The peers inside a `gaitcast validate` run: fitted per LOSO fold on that fold's
/// training trials (docs/method.md G21–G22), run over every held-out trial at gaitcast's instants
/// with the same sensed events, scored with gaitcast's scoring and merged in trial order.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "data/event_sensor_sim.hpp"
#include "validation/peers/peer_runner.hpp"
#include "validation/peers/peer_training.hpp"

namespace gaitcast::validation {

struct PeerValidationConfig {
  bool enabled = true;               ///< run the peers (`--no-peers` turns them off)
  PeerTrainingConfig training;       ///< grids and detector settings
  /// fixed-model only: the trials to fit the peers on (`--peer-train-data`, normally the data
  /// the model was trained on); null = the peers are not run, there being nothing to fit on.
  std::shared_ptr<const Dataset> fixed_model_training;
};

/// What was fitted for one fold (or why nothing was).
struct PeerFoldInfo {
  int fold = -1;
  std::shared_ptr<const PeerSettings> settings;  ///< null when fitting failed
  std::string failure;
};

struct PeerResults {
  std::map<std::string, ModelRun> runs;  ///< by peer name, merged over trials in trial order
  std::vector<PeerFoldInfo> folds;
  std::string not_run;                   ///< non-empty: why the peers were not run at all
  std::int64_t trials_without_fit = 0;   ///< trials of folds whose fit failed (reason in folds)
};

/// Names of the peers, in report order.
const std::vector<std::string>& peer_names();

/// Fits the peers of fold `fold`; on failure the reason is kept and null returned (the fold's
/// trials then count in trials_without_fit instead of crashing the run).
/// `sensor`: the run's simulated foot sensor (the kinds it reports decide how the peers fit).
std::shared_ptr<const PeerSettings> fit_fold_peers(const Dataset& train, const GaitModel& model,
                                                   const PeerValidationConfig& cfg, const EventSensorConfig& sensor,
                                                   int fold, PeerResults& out);

/// Which event kinds the sensor reports.
std::array<bool, kEvents> sensed_kinds(const EventSensorConfig& sensor);
/// The reports gaitcast's estimator gets in this trial (trial_runner.cpp draws them with the same
/// call: recorded events, trial span, sensor config, stream = trial index), for the peers.
std::vector<ArrivingEvent> peer_sensed_events(const Trial& trial, const EventSensorConfig& sensor, int trial_index);

/// Runs every peer over one trial. `sensed`: the events the foot sensor delivers in this trial
/// with their arrival times, exactly those gaitcast gets (empty without a sensor).
std::map<std::string, ModelRun> run_trial_peers(const PeerSettings& ps, const TrialTruth& truth, int trial_index,
                                                double warmup_end_s, double input_delay_s, const GaitModel& model,
                                                const std::vector<ArrivingEvent>& sensed);

/// Merges one trial's peer runs into the totals.
void merge_peer_runs(PeerResults& total, const std::map<std::string, ModelRun>& trial_runs);

}  // namespace gaitcast::validation

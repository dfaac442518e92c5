#pragma once
/// @file bridge_config.hpp
/// @brief Settings of gaitcast-encoder-bridge (keys in docs/services.md) and the sources
/// they describe.

#include <memory>
#include <string>
#include <vector>

#include "runtime/config_schema.hpp"
#include "svc/service_config.hpp"
#include "data/event_sensor_sim.hpp"
#include "encoder_bridge/joint_pipeline.hpp"

namespace gaitcast::bridge {

struct BridgeConfig {
  svc::CommonConfig common;
  double rate_hz = 100.0;      ///< publish rate per subject, Hz; 100..500
  double speed = 1.0;          ///< replay speed factor (source seconds per second); 0.1..20
  bool loop = true;            ///< restart sources at their end
  double duration_s = 0.0;     ///< stop after this long, s; 0 = until stopped / sources end
  int wait_for_readers = 0;    ///< start only once this many joint_state readers matched
  double wait_timeout_s = 30;  ///< ... or after this long, s (then start anyway)
  double cutoff_hz = 15.0;     ///< differentiator cutoff, Hz; below rate_hz / 2
  /// Spread the subjects over this many evenly spaced instants of each period (subject i in
  /// slot i mod n), as independent devices would be; 1 = every subject at the same instant
  /// (the worst case for the estimator). 1..100.
  int stagger_slots = 1;

  std::vector<std::string> replay_files;        ///< trials (.csv, .mot, .sto), one subject each
  std::vector<std::string> replay_subject_ids;  ///< ids for those; empty = from the file names
  bool replay_negate_knee = false;              ///< OpenSim gait2354/2392 knee sign

  int synthetic_subjects = 1;            ///< synthetic subjects synth01, synth02, ...
  std::string synthetic_prefix = "synth";
  std::uint64_t synthetic_seed = 1;
  double synthetic_walk_s = 120.0;       ///< generated walk length before looping, s
  double synthetic_noise_deg = 0.2;      ///< angle sensor noise std, deg
  std::string synthetic_velocity = "differentiate";  ///< or "exact"

  /// Foot sensor of every subject: "none", or "simulated" (its source's recorded events
  /// through simulate_event_sensor, as `gaitcast validate --event-sensor`).
  std::string events_source = "none";
  std::string events_kinds = "IC,TO";  ///< kinds reported, e.g. "IC" or "IC,TO"
  double events_delay_s = 0.0;         ///< report latency after the event, s
  double events_jitter_s = 0.0;        ///< std of the stamp error, s
  double events_miss = 0.0;            ///< probability that an event is not reported
  double events_false_rate_hz = 0.0;   ///< false reports per second and leg
  double events_confidence = 1.0;      ///< SensedGaitEvent.confidence of every report
  std::uint64_t events_seed = 1;
  std::string events_source_id = "sim-foot-sensor";
};

void add_keys(runtime::ConfigSchema& schema, BridgeConfig& config);
/// Cross-key checks; throws runtime::ConfigError naming the key.
void validate(const BridgeConfig& config);

/// The synthetic subjects' ids in order (prefix + 2 or 3 digits).
std::vector<std::string> synthetic_ids(const BridgeConfig& config);
/// The foot-sensor simulation the events.* keys describe (disabled for events.source "none").
EventSensorConfig event_sensor_config(const BridgeConfig& config);
/// One pipeline per subject, replay files first, each with its simulated foot sensor when
/// events.source is "simulated". Throws runtime::ConfigError for unreadable files, duplicate or
/// over-long ids, or a source without recorded events.
std::vector<std::unique_ptr<JointPipeline>> make_pipelines(const BridgeConfig& config);

}  // namespace gaitcast::bridge

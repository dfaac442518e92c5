#pragma once
/// @file estimator_service_config.hpp
/// @brief Settings of gaitcast-estimator (keys in docs/services.md): the service's own keys,
/// the subject shard, and the MHE settings (mhe.*, defaults = Table II via EstimatorConfig).

#include <string>
#include <vector>

#include "runtime/config_schema.hpp"
#include "svc/service_config.hpp"
#include "estimation/estimator_config.hpp"

namespace gaitcast::estimator {

struct EstimatorServiceConfig {
  svc::CommonConfig common;
  std::string model;             ///< gait model file (gaitcast train); required
  /// Estimator steps per second and subject, Hz (Table II: dt = 0.01 s). Faster inputs are
  /// decimated to it; mhe sample_time_s = 1 / rate_hz. 10..500.
  double rate_hz = 100.0;
  int max_subjects = 256;        ///< subjects served at once; 1..4096
  int workers = 0;               ///< worker threads; 0 = one per core
  int inbox_depth = 16;          ///< queued samples per subject before the oldest is dropped
  double max_steps_per_s = 0.0;  ///< G31: steps started per second, all subjects; 0 = no limit
  /// Bridge a sensor gap by prediction for at most this long after the last locked
  /// estimate, s (0 = never bridge). 0..10.
  double bridge_max_s = 1.0;
  /// A channel whose angle is bit-identical this long while another channel moves is masked
  /// as frozen (a stuck encoder) until it changes; 0 = off. Default 0.15 s (docs/reliability.md).
  double frozen_after_s = 0.15;
  /// A subject silent this long gets predicted states (bridging_gap) every period, s. Above
  /// the input's jitter (on a loaded, non-real-time host 10-20 ms), below what a controller
  /// tolerates. 0.001..1.
  double gap_after_s = 0.025;
  double subject_timeout_s = 60.0;  ///< forget a subject silent this long, s
  /// G32, with dds.ownership = exclusive only: a subject's states are withheld until it has
  /// been locked this long, s. 0..60.
  double takeover_hold_s = 1.0;
  /// G55: each subject's states also go to gaitcast/monitor/gait_state at this rate, Hz (0 = off).
  double monitor_hz = 25.0;
  std::vector<std::string> shard_subjects;  ///< serve only these ids (content filter); empty = all
  std::string shard_pattern;     ///< or ids matching this SQL LIKE pattern ('%' any, '_' one char)
  /// Sensed gait events further than this from the subject's newest JointState stamp are
  /// not on its stream clock (another host's or a restarted sensor's clock): refused as
  /// event_clock_mismatch before the estimator sees them (docs/method.md G30), s. 0.5..3600.
  double event_clock_window_s = 5.0;
  int event_inbox_depth = 16;    ///< queued sensed events per subject before the oldest is dropped
  EstimatorConfig mhe;           ///< mhe.sensed: the sensed_events.* keys (G8, G9)
  std::string mhe_formulation = "condensed";
  /// G16: the kinds the subjects' foot sensors report (sensed_events.kinds), to mhe.sensed.reports.
  std::vector<std::string> sensed_kinds;
};

void add_keys(runtime::ConfigSchema& schema, EstimatorServiceConfig& config);
/// Cross-key checks (including the core's validate()); throws runtime::ConfigError.
void validate(EstimatorServiceConfig& config);
/// The content-filter expression for the shard ("" = every subject).
std::string shard_filter(const EstimatorServiceConfig& config);

}  // namespace gaitcast::estimator

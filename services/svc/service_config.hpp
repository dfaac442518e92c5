#pragma once
/// @file service_config.hpp
/// @brief Settings every service shares (DDS participant, logging, status) and their keys.

#include <string>

#include "runtime/config_schema.hpp"
#include "dds/participant.hpp"

namespace gaitcast::svc {

struct CommonConfig {
  /// ServiceStatus.instance: tells shards and hosts apart. Default "main".
  std::string instance = "main";
  /// spdlog level: trace, debug, info, warn, error, critical, off. Default info.
  std::string log_level = "info";
  /// Seconds between two logs of the same recurring warning (rate limit). Default 5 s.
  double warn_interval_s = 5.0;
  /// DDS domain id, 0..232. Default 0 (env GAITCAST_DDS_DOMAIN).
  int domain_id = 0;
  /// Fast DDS XML profiles file; "" = $FASTRTPS_DEFAULT_PROFILES_FILE if set.
  std::string profiles_file;
  /// Participant profile in that file; "" = the loopback-only QoS built in code
  /// (env GAITCAST_DDS_PROFILE). Networked deployments name a profile explicitly.
  std::string participant_profile;
  /// Transports of the in-code loopback QoS: "udp" or "udp+shm" (env GAITCAST_DDS_TRANSPORTS).
  /// Default udp: measured cheaper (docs/services.md, capacity).
  std::string transports = "udp";
  /// Remove /dev/shm files of dead Fast DDS processes at start. Default true.
  bool shm_cleanup = true;
  /// Seconds between ServiceStatus samples. Default 1 s.
  double status_period_s = 1.0;
  /// A processing thread stuck this long in one item ends the service (exit code 70) so its
  /// supervisor restarts it (Fast DDS 2.9 writer deadlock, docs/services.md). Default 5 s.
  double stall_timeout_s = 5.0;
  /// A shutdown taking longer than this is cut short (exit code 71). Default 10 s.
  double shutdown_timeout_s = 10.0;
  /// Ownership of gait_state, gait_events and horizon/reply: "shared" or "exclusive" (fail-over
  /// of a primary and a standby, docs/method.md G32; env GAITCAST_DDS_OWNERSHIP). Every gaitcast
  /// process of a deployment must use the same. Default shared.
  std::string ownership = "shared";
  /// This instance's OwnershipStrength with "exclusive" (the key is the service's own, e.g.
  /// estimator.ownership_strength): the primary the higher. Default 0.
  int ownership_strength = 0;
};

/// Adds the keys service.instance, log.level, log.warn_interval_s, dds.domain_id,
/// dds.profiles_file, dds.participant_profile, dds.transports, dds.shm_cleanup,
/// status.period_s.
void add_common_keys(runtime::ConfigSchema& schema, CommonConfig& config);

/// Environment defaults (GAITCAST_DDS_DOMAIN, GAITCAST_DDS_PROFILE, GAITCAST_DDS_TRANSPORTS),
/// applied before the config file so the file and the command line win.
void apply_common_environment(runtime::ConfigSchema& schema);

dds::ParticipantConfig participant_config(const CommonConfig& config, const std::string& name);

}  // namespace gaitcast::svc

#include "svc/service_config.hpp"

#include <cstdlib>

#include "dds/message_bounds.hpp"

namespace gaitcast::svc {

void add_common_keys(runtime::ConfigSchema& s, CommonConfig& c) {
  runtime::StringRule id;
  id.max_length = dds::kMaxIdLength;  // string<32>: longer ids would be truncated silently
  id.allow_empty = false;
  id.id_chars = true;
  s.add_string("service.instance", &c.instance, id,
               "Instance name in ServiceStatus (tells shards and hosts apart)");
  runtime::StringRule level;
  level.choices = {"trace", "debug", "info", "warn", "error", "critical", "off"};
  s.add_string("log.level", &c.log_level, level, "Log level (Fast DDS's own log follows it)");
  s.add_double("log.warn_interval_s", &c.warn_interval_s, 0.1, 3600.0, "s",
               "Minimum time between two logs of the same recurring warning");
  s.add_int("dds.domain_id", &c.domain_id, 0, 232, "",
            "DDS domain id (env GAITCAST_DDS_DOMAIN)");
  s.add_string("dds.profiles_file", &c.profiles_file, runtime::StringRule{},
               "Fast DDS XML profiles file; empty: $FASTRTPS_DEFAULT_PROFILES_FILE if set");
  runtime::StringRule profile;
  profile.max_length = 256;
  s.add_string("dds.participant_profile", &c.participant_profile, profile,
               "Participant profile in the XML; empty: loopback-only QoS built in code "
               "(env GAITCAST_DDS_PROFILE)");
  runtime::StringRule transports;
  transports.choices = {"udp", "udp+shm"};
  s.add_string("dds.transports", &c.transports, transports,
               "Transports of the built-in loopback QoS (ignored with a participant profile; "
               "env GAITCAST_DDS_TRANSPORTS)");
  s.add_bool("dds.shm_cleanup", &c.shm_cleanup,
             "Remove /dev/shm files left by killed Fast DDS processes at start");
  runtime::StringRule ownership;
  ownership.choices = {"shared", "exclusive"};
  s.add_string("dds.ownership", &c.ownership, ownership,
               "Ownership of gait_state, gait_events and horizon replies: exclusive for a primary and a "
               "standby (G32); all gaitcast processes must agree (env GAITCAST_DDS_OWNERSHIP)");
  s.add_double("status.period_s", &c.status_period_s, 0.1, 60.0, "s",
               "Period of the ServiceStatus samples");
  s.add_double("service.stall_timeout_s", &c.stall_timeout_s, 0.5, 3600.0, "s",
               "A processing thread stuck this long in one sample ends the service (exit 70) for a restart");
  s.add_double("service.shutdown_timeout_s", &c.shutdown_timeout_s, 0.5, 600.0, "s",
               "A shutdown taking longer than this is cut short (exit 71)");
}

void apply_common_environment(runtime::ConfigSchema& s) {
  const std::pair<const char*, const char*> vars[] = {
      {"GAITCAST_DDS_DOMAIN", "dds.domain_id"},
      {"GAITCAST_DDS_PROFILE", "dds.participant_profile"},
      {"GAITCAST_DDS_TRANSPORTS", "dds.transports"},
      {"GAITCAST_DDS_OWNERSHIP", "dds.ownership"},
  };
  for (const auto& [var, key] : vars) {
    const char* value = std::getenv(var);
    if (value != nullptr && *value != '\0') {
      s.apply_value(key, value, std::string("environment ") + var);
    }
  }
}

dds::ParticipantConfig participant_config(const CommonConfig& c, const std::string& name) {
  dds::ParticipantConfig p;
  p.domain_id = static_cast<std::uint32_t>(c.domain_id);
  p.profiles_file = c.profiles_file;
  p.profile = c.participant_profile;
  p.name = name + "/" + c.instance;
  p.loopback_transports =
      c.transports == "udp+shm" ? dds::LoopbackTransports::kUdpAndShm : dds::LoopbackTransports::kUdp;
  p.ownership = c.ownership == "exclusive" ? dds::Ownership::kExclusive : dds::Ownership::kShared;
  p.ownership_strength = c.ownership_strength;
  return p;
}

}  // namespace gaitcast::svc

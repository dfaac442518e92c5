#include "dds/endpoint_qos.hpp"

#include "dds/participant.hpp"

namespace gaitcast::dds {

namespace {

using eprosima::fastrtps::Duration_t;

struct KindQos {
  fdds::ReliabilityQosPolicyKind reliability;
  fdds::DurabilityQosPolicyKind durability;
  int writer_depth;
  int reader_depth;
};

// Keep in step with deploy/profiles/local.xml (test_profiles checks it).
KindQos kind_qos(StreamKind kind) {
  using fdds::BEST_EFFORT_RELIABILITY_QOS;
  using fdds::RELIABLE_RELIABILITY_QOS;
  using fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  using fdds::VOLATILE_DURABILITY_QOS;
  switch (kind) {
    // A retransmitted encoder sample arrives after its successor: useless to the estimator.
    // The reader keeps 8 per subject so a briefly delayed listener thread loses nothing.
    case StreamKind::kSensor: return {BEST_EFFORT_RELIABILITY_QOS, VOLATILE_DURABILITY_QOS, 1, 8};
    // Every estimate matters to the prediction service; keep-last never blocks the estimator
    // on a slow reader (the oldest unacknowledged sample is replaced instead).
    case StreamKind::kEstimate: return {RELIABLE_RELIABILITY_QOS, VOLATILE_DURABILITY_QOS, 8, 8};
    // The client waits until its request writer has matched the service before sending, so
    // volatile suffices; the service's reader is deep because all clients share one instance.
    case StreamKind::kRequest: return {RELIABLE_RELIABILITY_QOS, VOLATILE_DURABILITY_QOS, 16, 64};
    // Transient local: a reply written before the service's reply writer has matched the
    // client's reader (discovery is asymmetric) is still delivered once it matches.
    case StreamKind::kReply: return {RELIABLE_RELIABILITY_QOS, TRANSIENT_LOCAL_DURABILITY_QOS, 64, 16};
    // An operator tool started later still sees each service's latest status at once.
    case StreamKind::kStatus: return {RELIABLE_RELIABILITY_QOS, TRANSIENT_LOCAL_DURABILITY_QOS, 1, 1};
    // Sensed gait events are sparse (at most 8 per stride) and each one corrects the phase:
    // reliable. Volatile: a late-joining estimator must not replay old events (they would be
    // judged Late anyway, G8). Keep-last per subject never blocks the sensor's driver; 8 cover
    // a second of unacknowledged events, more than max_age_s (0.3 s) of any use.
    case StreamKind::kEvent: return {RELIABLE_RELIABILITY_QOS, VOLATILE_DURABILITY_QOS, 8, 16};
  }
  return {RELIABLE_RELIABILITY_QOS, VOLATILE_DURABILITY_QOS, 8, 8};
}

// Fast DDS's default ResourceLimitsQosPolicy allows 10 instances: on a keyed topic the 11th
// subject's samples are rejected (on_sample_rejected) and never delivered. Keyed kinds get room
// for kMaxInstances subjects; memory still grows only with the subjects actually seen
// (allocated_samples is the initial reservation).
constexpr int kMaxInstances = 4096;

template <class Qos>
void keyed_limits(StreamKind kind, int depth, Qos& qos) {
  if (kind == StreamKind::kRequest || kind == StreamKind::kReply) return;  // unkeyed: one instance
  qos.resource_limits().max_instances = kMaxInstances;
  qos.resource_limits().max_samples_per_instance = depth;
  qos.resource_limits().max_samples = kMaxInstances * depth;
}

void throw_missing(const Participant& participant, const std::string& profile) {
  throw DdsError("endpoint profile '" + profile + "' not found in '" +
                 (participant.profiles_file().empty() ? std::string("(no profiles file)")
                                                      : participant.profiles_file()) +
                 "'");
}

}  // namespace

const char* to_string(StreamKind kind) {
  switch (kind) {
    case StreamKind::kSensor: return "sensor";
    case StreamKind::kEstimate: return "estimate";
    case StreamKind::kRequest: return "request";
    case StreamKind::kReply: return "reply";
    case StreamKind::kStatus: return "status";
    case StreamKind::kEvent: return "event";
  }
  return "?";
}

std::string writer_profile_name(StreamKind kind) {
  return std::string("gaitcast_") + to_string(kind) + "_writer";
}
std::string reader_profile_name(StreamKind kind) {
  return std::string("gaitcast_") + to_string(kind) + "_reader";
}

fdds::DataWriterQos code_writer_qos(StreamKind kind) {
  const KindQos k = kind_qos(kind);
  // From the library defaults, not publisher->get_default_datawriter_qos() (XML-dependent).
  fdds::DataWriterQos qos;
  qos.reliability().kind = k.reliability;
  qos.durability().kind = k.durability;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = k.writer_depth;
  // Synchronous: write() sends in the caller's thread, the lowest latency.
  qos.publish_mode().kind = fdds::SYNCHRONOUS_PUBLISH_MODE;
  // Off: keyed types cannot use it anyway, and it would add /dev/shm segments of its own.
  qos.data_sharing().off();
  // Default is 3 s: a lost reliable sample would be repaired only that late.
  qos.reliable_writer_qos().times.heartbeatPeriod = Duration_t(0, 100'000'000);
  // No writer-side content filtering: readers of a ContentFilteredTopic (the horizon clients'
  // reply readers, estimator shards) filter on receipt instead. Fast DDS 2.9's writer-side
  // filtering crashed the prediction service (SIGSEGV in ContentFilterInfo::cdr_serialize from
  // DataWriter::write, as in eProsima/Fast-DDS#4878) when 10 clients' filtered reply readers
  // went away during replies, and with 10 such readers every reply took ~100 ms (one
  // heartbeat period) instead of ~1 ms (tests/reliability/soak.py, docs/reliability.md).
  qos.writer_resource_limits().reader_filters_allocation = eprosima::fastrtps::ResourceLimitedContainerConfig(0, 0, 0);
  keyed_limits(kind, k.writer_depth, qos);
  return qos;
}

fdds::DataReaderQos code_reader_qos(StreamKind kind) {
  const KindQos k = kind_qos(kind);
  fdds::DataReaderQos qos;
  qos.reliability().kind = k.reliability;
  qos.durability().kind = k.durability;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = k.reader_depth;
  qos.data_sharing().off();
  keyed_limits(kind, k.reader_depth, qos);
  return qos;
}

bool ownership_applies(StreamKind kind) {
  return kind == StreamKind::kEstimate || kind == StreamKind::kReply;
}

void apply_ownership(Ownership ownership, std::int32_t strength, StreamKind kind, fdds::DataWriterQos& qos) {
  if (ownership != Ownership::kExclusive || !ownership_applies(kind)) return;
  qos.ownership().kind = fdds::EXCLUSIVE_OWNERSHIP_QOS;
  qos.ownership_strength().value = static_cast<std::uint32_t>(strength);
}

void apply_ownership(Ownership ownership, StreamKind kind, fdds::DataReaderQos& qos) {
  if (ownership != Ownership::kExclusive || !ownership_applies(kind)) return;
  qos.ownership().kind = fdds::EXCLUSIVE_OWNERSHIP_QOS;
}

void apply_failover_lease(Ownership ownership, fdds::DomainParticipantQos& qos) {
  if (ownership != Ownership::kExclusive) return;
  // G32: Fast DDS 2.9 releases a writer's ownership when its participant is dropped (lease
  // expired, then unmatched); writer liveliness QoS did not release it after kill -9.
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.leaseDuration = Duration_t(kFailoverLeaseSeconds);
  discovery.leaseDuration_announcementperiod = Duration_t(kFailoverAnnounceSeconds);
}

fdds::DataWriterQos resolve_writer_qos(const Participant& participant, StreamKind kind,
                                       const std::string& profile, QosSource* source) {
  const std::string name = profile.empty() ? writer_profile_name(kind) : profile;
  fdds::DataWriterQos qos;
  if (participant.publisher().get_datawriter_qos_from_profile(name, qos) ==
      ReturnCode::RETCODE_OK) {
    if (source) source->description = "XML profile " + name;
    return qos;
  }
  if (!profile.empty()) throw_missing(participant, profile);
  if (source) source->description = std::string("built-in ") + to_string(kind);
  return code_writer_qos(kind);
}

fdds::DataReaderQos resolve_reader_qos(const Participant& participant, StreamKind kind,
                                       const std::string& profile, QosSource* source) {
  const std::string name = profile.empty() ? reader_profile_name(kind) : profile;
  fdds::DataReaderQos qos;
  if (participant.subscriber().get_datareader_qos_from_profile(name, qos) ==
      ReturnCode::RETCODE_OK) {
    if (source) source->description = "XML profile " + name;
    return qos;
  }
  if (!profile.empty()) throw_missing(participant, profile);
  if (source) source->description = std::string("built-in ") + to_string(kind);
  return code_reader_qos(kind);
}

}  // namespace gaitcast::dds

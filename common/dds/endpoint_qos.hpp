#pragma once
/// @file endpoint_qos.hpp
/// @brief DataWriter/DataReader QoS per kind of topic, from XML profiles or built in code.
///
/// Each kind has a writer and a reader profile named gaitcast_<kind>_writer / _reader in
/// deploy/profiles/*.xml. When the loaded XML has that profile it wins; otherwise the QoS built
/// here is used, which mirrors deploy/profiles/local.xml (a test keeps the two equal).
/// The reasons for each choice are in local.xml and docs/topics.md.

#include <cstdint>
#include <string>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

namespace gaitcast::dds {

namespace fdds = eprosima::fastdds::dds;
class Participant;
enum class Ownership;

enum class StreamKind {
  kSensor,    ///< joint_state: best effort, keep last; a late sample is worthless
  kEstimate,  ///< gait_state, gait_events: reliable, keep last 8
  kRequest,   ///< horizon requests: reliable, volatile
  kReply,     ///< horizon replies: reliable, transient local (covers the match race)
  kStatus,    ///< service_status: reliable, transient local keep last 1 (late joiners see it)
  kEvent,     ///< sensed_events: reliable, volatile, keep last 8 / 16 per subject
};

/// "sensor", "estimate", "request", "reply", "status", "event".
const char* to_string(StreamKind kind);
/// "gaitcast_<kind>_writer" / "gaitcast_<kind>_reader".
std::string writer_profile_name(StreamKind kind);
std::string reader_profile_name(StreamKind kind);

/// The QoS built in code for `kind` (mirrors deploy/profiles/local.xml).
fdds::DataWriterQos code_writer_qos(StreamKind kind);
fdds::DataReaderQos code_reader_qos(StreamKind kind);

/// Where an endpoint's QoS came from, for the start-up log.
struct QosSource {
  std::string description;  ///< e.g. "XML profile gaitcast_sensor_writer" or "built-in sensor"
};

/// QoS for a writer of `kind` on `participant`: the XML profile `profile` if non-empty (throws
/// DdsError when absent), else the conventional profile when present in the loaded XML, else
/// code_writer_qos(kind).
fdds::DataWriterQos resolve_writer_qos(const Participant& participant, StreamKind kind,
                                       const std::string& profile, QosSource* source = nullptr);
fdds::DataReaderQos resolve_reader_qos(const Participant& participant, StreamKind kind,
                                       const std::string& profile, QosSource* source = nullptr);

/// True for the kinds whose ownership follows ParticipantConfig::ownership (estimate, reply).
bool ownership_applies(StreamKind kind);
/// With Ownership::kExclusive, `qos` of an estimate or reply writer becomes EXCLUSIVE with
/// `strength`, and readers of those kinds ask EXCLUSIVE (docs/method.md G32).
void apply_ownership(Ownership ownership, std::int32_t strength, StreamKind kind, fdds::DataWriterQos& qos);
void apply_ownership(Ownership ownership, StreamKind kind, fdds::DataReaderQos& qos);
/// G32: with Ownership::kExclusive the participant announces itself every
/// kFailoverAnnounceSeconds and is dropped by its peers kFailoverLeaseSeconds after its last
/// message, which hands a killed owner's subjects to the next strongest writer.
void apply_failover_lease(Ownership ownership, fdds::DomainParticipantQos& qos);
inline constexpr double kFailoverLeaseSeconds = 0.2;
inline constexpr double kFailoverAnnounceSeconds = 0.05;

}  // namespace gaitcast::dds

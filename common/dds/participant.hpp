#pragma once
/// @file participant.hpp
/// @brief RAII DomainParticipant: loopback-only QoS by default, XML profiles on request.
///
/// Network safety: with no participant profile named, the participant is built from
/// loopback_participant_qos(), never from Fast DDS defaults (which multicast discovery on every
/// interface). A networked deployment has to name an XML profile explicitly.

#include <cstdint>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastrtps/types/TypesBase.h>

namespace gaitcast::dds {

namespace fdds = eprosima::fastdds::dds;
/// Fast DDS 2.9 keeps ReturnCode_t in fastrtps::types (fdds has it only inside some classes).
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

/// Thrown when a DDS entity cannot be created or configured. The message names what failed.
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Transports of the in-code loopback QoS. Both keep every packet on lo.
enum class LoopbackTransports {
  /// UDPv4 on 127.0.0.1 plus shared memory. Fast DDS 2.9 then sends each user sample to a
  /// same-host reader over BOTH transports (the receiver drops the duplicate): more DDS CPU
  /// than either alone (docs/services.md, "Benchmarks").
  kUdpAndShm,
  /// UDPv4 on 127.0.0.1 only: one send per sample and reader, no /dev/shm files at all;
  /// Cyclone DDS interop works the same (it never uses Fast DDS's shared memory).
  kUdp,
};

/// Ownership of the estimate- and reply-kind topics (gait_state, gait_events, horizon/reply).
/// OWNERSHIP is request/offered with an exact match: a SHARED reader never matches an EXCLUSIVE
/// writer, so every process of one deployment must use the same choice (docs/topics.md).
enum class Ownership {
  kShared,     ///< every writer's samples are delivered (the default; what outside apps get)
  kExclusive,  ///< per subject only the strongest live writer's (fail-over, docs/method.md G32)
};

struct ParticipantConfig {
  /// DDS domain id, 0..232 (the UDP port formula limits it). Tests use their own ids.
  std::uint32_t domain_id = 0;
  /// Fast DDS XML profiles file. Empty: the file in $FASTRTPS_DEFAULT_PROFILES_FILE, if set
  /// (Fast DDS 2.9 ignores FASTDDS_DEFAULT_PROFILES_FILE).
  std::string profiles_file;
  /// Participant profile in the loaded XML (e.g. "gaitcast_local"). Empty: the loopback-only
  /// QoS built in code, whatever the XML's default profile says.
  std::string profile;
  /// Participant name shown by discovery tools (e.g. "gaitcast-estimator").
  std::string name = "gaitcast";
  /// Transports when `profile` is empty (the XML profiles gaitcast_local and
  /// gaitcast_local_udp are the same two choices).
  LoopbackTransports loopback_transports = LoopbackTransports::kUdpAndShm;
  /// Announce TypeInformation/TypeObject in discovery. Off by default: Cyclone DDS 0.10 drops
  /// Fast DDS endpoints that announce it, and Fast DDS matches by type name without it
  /// (content filters still work: they use the locally registered TypeObject).
  bool send_type_information = false;
  /// kExclusive: estimate and reply writers and readers of this participant ask EXCLUSIVE
  /// ownership, writers with `ownership_strength`, and the participant gets the G32 lease.
  Ownership ownership = Ownership::kShared;
  /// OwnershipStrength of this participant's estimate and reply writers (kExclusive only):
  /// the primary gets the higher value, its standby a lower one.
  std::int32_t ownership_strength = 0;
};

/// Ownership named by $GAITCAST_DDS_OWNERSHIP ("exclusive" or "shared"; unset or empty:
/// shared), for tools and clients without a configuration of their own. Throws DdsError on
/// any other value.
Ownership ownership_from_environment();

/// The loopback-only participant QoS: builtin transports off, UDPv4 restricted to 127.0.0.1
/// (its SPDP multicast group is then joined, sent and received on lo only) and, with
/// kUdpAndShm, shared memory.
fdds::DomainParticipantQos loopback_participant_qos(
    const std::string& name, LoopbackTransports transports = LoopbackTransports::kUdpAndShm);

/// Every locator or transport restriction of `qos` that would let traffic leave the host:
/// builtin transports on, a UDP/TCP transport without a loopback-only whitelist, or an
/// explicit non-loopback locator. Empty means loopback only. Used by tests and to warn when a
/// networked profile is in use.
std::vector<std::string> non_loopback_reasons(const fdds::DomainParticipantQos& qos);

/// The kernel's cap on a socket's send buffer (net.core.wmem_max), bytes; 0 when unknown.
std::uint64_t kernel_send_buffer_max();
/// The UDP/TCP transports of `qos` asking for a send buffer above `kernel_max`, which the kernel
/// silently caps (docs/method.md G35). Empty when every request fits or kernel_max is 0.
std::vector<std::string> capped_send_buffers(const fdds::DomainParticipantQos& qos, std::uint64_t kernel_max);

/// Owns one DomainParticipant with one default Publisher and Subscriber.
///
/// Create it with Participant::create(); topics, writers and readers keep a shared_ptr to it,
/// so it is deleted (delete_contained_entities, then delete_participant) only after the last
/// of them, whatever order the owner destroys them in. Thread-safe.
class Participant {
 public:
  static std::shared_ptr<Participant> create(const ParticipantConfig& config);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  fdds::DomainParticipant& get() const { return *participant_; }
  fdds::Publisher& publisher() const { return *publisher_; }
  fdds::Subscriber& subscriber() const { return *subscriber_; }
  const ParticipantConfig& config() const { return config_; }
  /// The XML file whose profiles were loaded ("" when none).
  const std::string& profiles_file() const { return profiles_file_; }
  /// The QoS the participant was created with.
  const fdds::DomainParticipantQos& qos() const { return qos_; }

  /// Serialises create/delete of topics and type registration on this participant.
  std::mutex& entity_mutex() const { return entity_mutex_; }

 private:
  explicit Participant(const ParticipantConfig& config);

  ParticipantConfig config_;
  std::string profiles_file_;
  fdds::DomainParticipantQos qos_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  mutable std::mutex entity_mutex_;
};

using ParticipantPtr = std::shared_ptr<Participant>;

}  // namespace gaitcast::dds

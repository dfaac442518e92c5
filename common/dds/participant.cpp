#include "dds/participant.hpp"

#include "dds/endpoint_qos.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

namespace gaitcast::dds {

namespace {

namespace rtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

constexpr const char* kProfilesEnv = "FASTRTPS_DEFAULT_PROFILES_FILE";

bool is_loopback_address(const std::string& ip) {
  return ip.rfind("127.", 0) == 0 || ip == "::1";
}

void check_locators(const eprosima::fastrtps::rtps::LocatorList_t& list, const char* what,
                    std::vector<std::string>& reasons) {
  for (const Locator_t& loc : list) {
    if (loc.kind == LOCATOR_KIND_SHM) continue;
    // Multicast goes out only through the transport's whitelisted interfaces, checked below.
    if (IPLocator::isMulticast(loc)) continue;
    const std::string ip = IPLocator::ip_to_string(loc);
    if (!is_loopback_address(ip)) reasons.push_back(std::string(what) + " has locator " + ip);
  }
}

/// The profiles file to load: the configured one, else $FASTRTPS_DEFAULT_PROFILES_FILE.
std::string resolve_profiles_file(const ParticipantConfig& config) {
  if (!config.profiles_file.empty()) return config.profiles_file;
  const char* env = std::getenv(kProfilesEnv);
  return env != nullptr ? std::string(env) : std::string();
}

}  // namespace

fdds::DomainParticipantQos loopback_participant_qos(const std::string& name,
                                                    LoopbackTransports transports) {
  // Start from the library's built-in defaults, not get_default_participant_qos(): the latter
  // reflects whatever XML default profile happens to be loaded.
  fdds::DomainParticipantQos qos;
  qos.name(name);
  auto udp = std::make_shared<rtps::UDPv4TransportDescriptor>();
  // Only 127.0.0.1: default unicast locators, the SPDP multicast group membership and every
  // send socket are limited to lo (checked with tcpdump and /proc/net/igmp).
  udp->interfaceWhiteList = {"127.0.0.1"};
  // 4 MiB socket buffers (the kernel caps them at net.core.[rw]mem_max): bursts of dozens of
  // subjects' samples per tick overflow the 208 KiB default, and every loss on a reliable
  // topic means a repair, which Fast DDS 2.9 sends from its flow-controller thread.
  udp->sendBufferSize = 4u << 20;
  udp->receiveBufferSize = 4u << 20;
  qos.transport().use_builtin_transports = false;
  qos.transport().user_transports = {udp};
  if (transports == LoopbackTransports::kUdpAndShm) {
    qos.transport().user_transports.push_back(std::make_shared<rtps::SharedMemTransportDescriptor>());
  }
  return qos;
}

std::vector<std::string> non_loopback_reasons(const fdds::DomainParticipantQos& qos) {
  std::vector<std::string> reasons;
  if (qos.transport().use_builtin_transports) {
    reasons.emplace_back("builtin transports are on (UDPv4 on every interface)");
  }
  for (const auto& descriptor : qos.transport().user_transports) {
    if (std::dynamic_pointer_cast<rtps::SharedMemTransportDescriptor>(descriptor)) continue;
    auto socket = std::dynamic_pointer_cast<rtps::SocketTransportDescriptor>(descriptor);
    if (!socket) {
      reasons.emplace_back("a transport that is neither shared memory nor UDP/TCP");
      continue;
    }
    if (socket->interfaceWhiteList.empty()) {
      reasons.emplace_back("a UDP/TCP transport without interfaceWhiteList (every interface)");
    }
    for (const std::string& ip : socket->interfaceWhiteList) {
      if (!is_loopback_address(ip)) reasons.push_back("interfaceWhiteList allows " + ip);
    }
  }
  const auto& wire = qos.wire_protocol();
  check_locators(wire.default_unicast_locator_list, "default unicast", reasons);
  check_locators(wire.builtin.metatrafficUnicastLocatorList, "metatraffic unicast", reasons);
  check_locators(wire.builtin.initialPeersList, "initial peers", reasons);
  for (const auto& server : wire.builtin.discovery_config.m_DiscoveryServers) {
    check_locators(server.metatrafficUnicastLocatorList, "discovery server", reasons);
  }
  // Fast DDS 2.9 turns SIMPLE discovery into a Discovery Server client when this is set.
  const char* ros_ds = std::getenv("ROS_DISCOVERY_SERVER");
  if (ros_ds != nullptr && *ros_ds != '\0' && !is_loopback_address(ros_ds)) {
    reasons.push_back(std::string("ROS_DISCOVERY_SERVER=") + ros_ds);
  }
  return reasons;
}

std::uint64_t kernel_send_buffer_max() {
  std::ifstream in("/proc/sys/net/core/wmem_max");
  std::uint64_t bytes = 0;
  return (in >> bytes) ? bytes : 0;
}

std::vector<std::string> capped_send_buffers(const fdds::DomainParticipantQos& qos, std::uint64_t kernel_max) {
  std::vector<std::string> out;
  if (kernel_max == 0) return out;
  for (const auto& descriptor : qos.transport().user_transports) {
    auto socket = std::dynamic_pointer_cast<rtps::SocketTransportDescriptor>(descriptor);
    if (socket && socket->sendBufferSize > kernel_max) {
      out.push_back("sendBufferSize " + std::to_string(socket->sendBufferSize) + " > net.core.wmem_max " +
                    std::to_string(kernel_max));
    }
  }
  return out;
}

Ownership ownership_from_environment() {
  const char* env = std::getenv("GAITCAST_DDS_OWNERSHIP");
  if (env == nullptr || *env == '\0' || std::string(env) == "shared") return Ownership::kShared;
  if (std::string(env) == "exclusive") return Ownership::kExclusive;
  throw DdsError(std::string("GAITCAST_DDS_OWNERSHIP must be shared or exclusive, not '") + env + "'");
}

std::shared_ptr<Participant> Participant::create(const ParticipantConfig& config) {
  return std::shared_ptr<Participant>(new Participant(config));
}

Participant::Participant(const ParticipantConfig& config) : config_(config) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // create_participant() would load the default profiles implicitly; doing it first makes
  // get_default_*_qos() and the named profiles below reflect them.
  factory->load_profiles();
  profiles_file_ = resolve_profiles_file(config_);
  if (!profiles_file_.empty()) {
    const char* origin = config_.profiles_file.empty() ? kProfilesEnv : "profiles file";
    if (!std::filesystem::is_regular_file(profiles_file_)) {
      throw DdsError(std::string(origin) + " '" + profiles_file_ + "' is not a readable file");
    }
    if (factory->load_XML_profiles_file(profiles_file_) != ReturnCode::RETCODE_OK) {
      throw DdsError(std::string(origin) + " '" + profiles_file_ +
                     "' could not be parsed (Fast DDS logs the XML error)");
    }
  }

  if (config_.profile.empty()) {
    qos_ = loopback_participant_qos(config_.name, config_.loopback_transports);
  } else {
    if (factory->get_participant_qos_from_profile(config_.profile, qos_) !=
        ReturnCode::RETCODE_OK) {
      throw DdsError("participant profile '" + config_.profile + "' not found in '" +
                     (profiles_file_.empty() ? std::string("(no profiles file)") : profiles_file_) +
                     "'");
    }
    qos_.name(config_.name);
  }
  apply_failover_lease(config_.ownership, qos_);
  // Informational: a networked profile is a deliberate choice, but it should be visible in
  // the log. (With the loopback QoS only ROS_DISCOVERY_SERVER can show up here; the
  // whitelisted sockets still cannot send off the host, but discovery then goes to that
  // server instead of the loopback multicast group.)
  const auto reasons = non_loopback_reasons(qos_);
  if (!reasons.empty()) {
    std::ostringstream msg;
    msg << "participant '" << config_.name << "' ("
        << (config_.profile.empty() ? std::string("loopback QoS") : "profile " + config_.profile)
        << ") is not loopback-only:";
    for (const auto& r : reasons) msg << " [" << r << "]";
    EPROSIMA_LOG_WARNING(GAITCAST_DDS, msg.str());
  }

  // G35: a capped send buffer fills on a stalled link before the device queue does, and then
  // same-host peers (same socket) lose samples and announcements too.
  for (const auto& capped : capped_send_buffers(qos_, kernel_send_buffer_max())) {
    EPROSIMA_LOG_WARNING(GAITCAST_DDS, "participant '" << config_.name << "': " << capped
                                           << ": the kernel caps it; raise net.core.wmem_max "
                                              "(deploy/profiles/exo-labpc.sysctl.conf, docs/method.md G35)");
  }
  participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(config_.domain_id),
                                             qos_, nullptr, fdds::StatusMask::none());
  if (participant_ == nullptr) {
    throw DdsError("cannot create participant '" + config_.name + "' on domain " +
                   std::to_string(config_.domain_id) +
                   (config_.profile.empty() ? " (loopback QoS)" : " with profile '" + config_.profile + "'") +
                   "; with the secure profile this usually means a certificate or permissions path");
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    participant_ = nullptr;
    throw DdsError("cannot create publisher/subscriber for participant '" + config_.name + "'");
  }
}

Participant::~Participant() {
  if (participant_ == nullptr) return;
  // Writers, readers and topics have normally been deleted by their owners already (they hold
  // this object alive); this also removes the publisher and subscriber.
  if (participant_->delete_contained_entities() != ReturnCode::RETCODE_OK) {
    EPROSIMA_LOG_ERROR(GAITCAST_DDS, "delete_contained_entities failed for " << config_.name);
  }
  // Deleting the participant closes its transports, which removes its /dev/shm files.
  if (fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_) !=
      ReturnCode::RETCODE_OK) {
    EPROSIMA_LOG_ERROR(GAITCAST_DDS, "delete_participant failed for " << config_.name);
  }
}

}  // namespace gaitcast::dds

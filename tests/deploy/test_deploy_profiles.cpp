// The networked profiles of deploy/profiles, rendered with every address 127.0.0.1 (fixture
// deploy_render_loopback_profiles), create real participants whose QoS is what the files
// promise: builtin transports off, unicast only, the peers / discovery server as written. With
// those addresses they are loopback-only, so exo-labpc can also exchange samples here; the
// two-host tests (two_host_*.sh) repeat the exchange across a veth pair.
// Each TEST runs in its own process (gtest_discover_tests), so each loads only one XML file.
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include <fastrtps/config.h>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <gaitcastPubSubTypes.h>

#include "dds/participant.hpp"
#include "dds/reader.hpp"
#include "dds/topic_names.hpp"
#include "dds/writer.hpp"
#include "dds_test_support.hpp"
#include "standin_samples.hpp"

namespace gaitcast::dds {
namespace {

using namespace std::chrono_literals;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::LocatorList_t;

const std::string kRendered = GAITCAST_DEPLOY_TEST_DIR "/profiles/";
const std::string kTemplates = GAITCAST_SOURCE_DIR "/deploy/profiles/";

ParticipantPtr make(const std::string& file, const std::string& profile, std::uint32_t domain) {
  ParticipantConfig config;
  config.domain_id = domain;
  config.profiles_file = file;
  config.profile = profile;
  config.name = "test-" + profile;
  return Participant::create(config);
}

std::vector<std::string> addresses(const LocatorList_t& list) {
  std::vector<std::string> out;
  for (const auto& loc : list) out.push_back(IPLocator::ip_to_string(loc));
  return out;
}

/// The one UDPv4 transport of `qos` (the profiles define exactly one).
std::shared_ptr<eprosima::fastdds::rtps::UDPv4TransportDescriptor> udp_of(
    const fdds::DomainParticipantQos& qos) {
  EXPECT_EQ(qos.transport().user_transports.size(), 1u);
  if (qos.transport().user_transports.empty()) return nullptr;
  return std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(
      qos.transport().user_transports.front());
}

void expect_unicast_only(const fdds::DomainParticipantQos& qos) {
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  const auto& builtin = qos.wire_protocol().builtin;
  // Explicit unicast metatraffic and no multicast list: Fast DDS opens no multicast listener.
  EXPECT_EQ(addresses(builtin.metatrafficUnicastLocatorList), std::vector<std::string>{"127.0.0.1"});
  EXPECT_TRUE(builtin.metatrafficMulticastLocatorList.empty());
  EXPECT_TRUE(qos.wire_protocol().default_multicast_locator_list.empty());
  EXPECT_EQ(addresses(qos.wire_protocol().default_unicast_locator_list),
            std::vector<std::string>{"127.0.0.1"});
  // Rendered to 127.0.0.1 the profile is loopback-only by the project's own check.
  EXPECT_TRUE(non_loopback_reasons(qos).empty());
}

TEST(DeployProfiles, ExoLabpcIsUnicastWithBothHostsAsPeers) {
  for (const char* profile : {"gaitcast_exo", "gaitcast_labpc"}) {
    SCOPED_TRACE(profile);
    auto participant = make(kRendered + "exo-labpc-loopback.xml", profile, 160);
    const auto& qos = participant->qos();
    expect_unicast_only(qos);
    const auto udp = udp_of(qos);
    ASSERT_NE(udp, nullptr);
    EXPECT_EQ(udp->interfaceWhiteList, std::vector<std::string>{"127.0.0.1"});
    EXPECT_EQ(udp->maxInitialPeersRange, 16u);
    // G33: a stalled link drops datagrams instead of blocking the services' write().
    EXPECT_TRUE(udp->non_blocking_send);
    // G35: the socket holds more than a device queue, so a stalled link drops at the device and
    // same-host peers, which share this socket, still get every datagram and announcement.
    EXPECT_EQ(udp->sendBufferSize, 4194304u);
    EXPECT_TRUE(capped_send_buffers(qos, 4194304).empty());
    EXPECT_EQ(capped_send_buffers(qos, 212992).size(), 1u);  // Debian's default net.core.wmem_max
    // Both hosts are 127.0.0.1 here; a LocatorList keeps one copy of equal locators.
    EXPECT_EQ(addresses(qos.wire_protocol().builtin.initialPeersList),
              std::vector<std::string>{"127.0.0.1"});
    EXPECT_EQ(qos.wire_protocol().builtin.discovery_config.discoveryProtocol,
              eprosima::fastrtps::rtps::DiscoveryProtocol_t::SIMPLE);
    EXPECT_EQ(qos.wire_protocol().builtin.discovery_config.leaseDuration.seconds, 3);
  }
}

TEST(DeployProfiles, ExoLabpcPeersExchangeSamples) {
  test::disable_intraprocess_delivery();
  auto exo = make(kRendered + "exo-labpc-loopback.xml", "gaitcast_exo", 161);
  auto labpc = make(kRendered + "exo-labpc-loopback.xml", "gaitcast_labpc", 161);
  Topic<msg::GaitEventsPubSubType> exo_topic(exo, kGaitEventsTopic);
  Topic<msg::GaitEventsPubSubType> labpc_topic(labpc, kGaitEventsTopic);
  std::atomic<int> received{0};
  Reader<msg::GaitEventsPubSubType> reader(labpc_topic, StreamKind::kEstimate,
                                           [&](msg::GaitEvents&&, const fdds::SampleInfo&) { ++received; });
  Writer<msg::GaitEventsPubSubType> writer(exo_topic, StreamKind::kEstimate);
  ASSERT_TRUE(writer.wait_for_readers(1, 20s)) << "unicast initial peers did not discover";
  ASSERT_TRUE(reader.wait_for_writers(1, 20s));
  for (std::uint64_t seq = 1; seq <= 20; ++seq) {
    ASSERT_EQ(writer.write(standin::gait_events("s1", seq, 100.0, 0)), WriteStatus::kOk);
  }
  EXPECT_TRUE(test::wait_until([&] { return received.load() == 20; }, 20s)) << received.load();
}

TEST(DeployProfiles, DiscoveryServerClientsNameTheServer) {
  for (const char* profile : {"gaitcast_ds_exo", "gaitcast_ds_labpc"}) {
    SCOPED_TRACE(profile);
    // No server runs here: creating the client is what validates the profile; the two-host
    // test runs `fastdds discovery` and exchanges samples through it.
    auto participant = make(kRendered + "discovery-server-loopback.xml", profile, 162);
    const auto& qos = participant->qos();
    expect_unicast_only(qos);
    const auto& discovery = qos.wire_protocol().builtin.discovery_config;
    EXPECT_EQ(discovery.discoveryProtocol, eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT);
    ASSERT_EQ(discovery.m_DiscoveryServers.size(), 1u);
    const auto& server = discovery.m_DiscoveryServers.front();
    // The prefix `fastdds discovery -i 0` uses.
    std::ostringstream prefix;
    prefix << server.guidPrefix;
    EXPECT_EQ(prefix.str(), "44.53.00.5f.45.50.52.4f.53.49.4d.41");
    ASSERT_EQ(server.metatrafficUnicastLocatorList.size(), 1u);
    const auto& loc = *server.metatrafficUnicastLocatorList.begin();
    EXPECT_EQ(IPLocator::ip_to_string(loc), "127.0.0.1");
    EXPECT_EQ(loc.port, 11811u);
  }
}

TEST(DeployProfiles, FastDds29DoesNotExpandPlaceholders) {
  // Why deploy/profiles/render exists: Fast DDS 2.9 takes ${VAR} literally (or refuses the
  // template), and this fails if a 2.9 build ever expanded it. Another version may: it skips.
  ::setenv("GAITCAST_EXO_IP", "127.0.0.1", 1);
  ::setenv("GAITCAST_LABPC_IP", "127.0.0.1", 1);
  ParticipantPtr participant;
  try {
    participant = make(kTemplates + "exo-labpc.xml", "gaitcast_exo", 163);
  } catch (const DdsError& e) {
    SUCCEED() << "unrendered template refused: " << e.what();
    return;
  }
  const auto udp = udp_of(participant->qos());
  ASSERT_NE(udp, nullptr);
  ASSERT_FALSE(udp->interfaceWhiteList.empty());
  if (udp->interfaceWhiteList.front() == "127.0.0.1") {
#if FASTRTPS_VERSION_MAJOR == 2 && FASTRTPS_VERSION_MINOR == 9
    FAIL() << "Fast DDS " FASTRTPS_VERSION_STR " expanded ${VAR}: docs/dds-notes and deploy/profiles/render are wrong";
#else
    GTEST_SKIP() << "Fast DDS " FASTRTPS_VERSION_STR " expands ${VAR} in XML: rendering is optional here";
#endif
  }
  EXPECT_EQ(udp->interfaceWhiteList.front(), "${GAITCAST_EXO_IP}");
}

}  // namespace
}  // namespace gaitcast::dds

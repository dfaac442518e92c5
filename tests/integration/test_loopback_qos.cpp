// Network safety of the default participant: the in-code QoS (and the local XML profiles)
// contain no way off the host, and what a participant actually announces in discovery is
// loopback (127.0.0.1), shared memory, or the SPDP multicast group (joined on lo only).
#include <gtest/gtest.h>

#include <mutex>
#include <vector>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastrtps/utils/IPLocator.h>

#include "dds/participant.hpp"
#include "dds_test_support.hpp"

namespace gaitcast::dds {
namespace {

using namespace std::chrono_literals;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

TEST(LoopbackQos, InCodeQosHasNoNonLoopbackPath) {
  for (auto transports : {LoopbackTransports::kUdpAndShm, LoopbackTransports::kUdp}) {
    const auto qos = loopback_participant_qos("t", transports);
    EXPECT_FALSE(qos.transport().use_builtin_transports);
    EXPECT_TRUE(non_loopback_reasons(qos).empty());
  }
  // The checker is not vacuous: Fast DDS's default QoS is reported.
  EXPECT_FALSE(non_loopback_reasons(fdds::DomainParticipantQos()).empty());
}

TEST(LoopbackQos, CreatedParticipantKeepsTheLoopbackQos) {
  auto participant = test::make_participant(147, "loopback-created");
  const auto qos = participant->get().get_qos();
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  EXPECT_EQ(qos.transport().user_transports.size(), 2u);
  EXPECT_TRUE(non_loopback_reasons(qos).empty());
}

TEST(LoopbackQos, LocalXmlProfilesAreLoopbackOnly) {
  for (const char* profile : {"gaitcast_local", "gaitcast_local_udp"}) {
    ParticipantConfig config;
    config.domain_id = 148;
    config.profiles_file = GAITCAST_SOURCE_DIR "/deploy/profiles/local.xml";
    config.profile = profile;
    auto participant = Participant::create(config);
    EXPECT_TRUE(non_loopback_reasons(participant->qos()).empty()) << profile;
  }
}

// Collects the locators other participants announce.
class AnnouncedLocators : public fdds::DomainParticipantListener {
 public:
  void on_participant_discovery(fdds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status != eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (std::string(info.info.m_participantName.c_str()) != "loopback-announcer") return;
    for (const auto* list : {&info.info.metatraffic_locators, &info.info.default_locators}) {
      for (const Locator_t& l : list->unicast) unicast_.push_back(l);
      for (const Locator_t& l : list->multicast) multicast_.push_back(l);
    }
    seen_ = true;
  }
  bool seen() const { std::lock_guard<std::mutex> l(mutex_); return seen_; }
  std::vector<Locator_t> unicast() const { std::lock_guard<std::mutex> l(mutex_); return unicast_; }
  std::vector<Locator_t> multicast() const { std::lock_guard<std::mutex> l(mutex_); return multicast_; }

 private:
  mutable std::mutex mutex_;
  bool seen_ = false;
  std::vector<Locator_t> unicast_, multicast_;
};

// What the receiving participant keeps of an announcement: Fast DDS 2.9 drops the UDP
// locators of a same-host peer that also offers shared memory, so only the UDP-only variant
// must show its 127.0.0.1 locators here (on the wire both kinds are announced).
void check_announced_locators(std::uint32_t domain, LoopbackTransports transports) {
  AnnouncedLocators listener;
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // The observer is loopback-only too (the same in-code QoS), never Fast DDS's default.
  fdds::DomainParticipant* observer = factory->create_participant(
      domain, loopback_participant_qos("loopback-observer", transports), &listener,
      fdds::StatusMask::none());
  ASSERT_NE(observer, nullptr);
  {
    auto announcer = test::make_participant(domain, "loopback-announcer", transports);
    EXPECT_TRUE(test::wait_until([&] { return listener.seen(); }, 10s));
  }
  factory->delete_participant(observer);

  const auto unicast = listener.unicast();
  EXPECT_FALSE(unicast.empty());
  bool has_udp = false;
  for (const Locator_t& l : unicast) {
    if (l.kind == LOCATOR_KIND_SHM) continue;
    EXPECT_EQ(l.kind, LOCATOR_KIND_UDPv4);
    EXPECT_EQ(IPLocator::ip_to_string(l), "127.0.0.1") << "announced unicast locator off lo";
    has_udp = true;
  }
  if (transports == LoopbackTransports::kUdp) {
    EXPECT_TRUE(has_udp);
  }
  for (const Locator_t& l : listener.multicast()) {
    EXPECT_EQ(IPLocator::ip_to_string(l), "239.255.0.1");
  }
}

TEST(LoopbackQos, AnnouncedLocatorsAreLoopbackOrSharedMemory) {
  check_announced_locators(152, LoopbackTransports::kUdpAndShm);
}

TEST(LoopbackQos, UdpOnlyVariantAnnouncesOnly127001) {
  check_announced_locators(153, LoopbackTransports::kUdp);
}

}  // namespace
}  // namespace gaitcast::dds

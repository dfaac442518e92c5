// DDS Security with the secure profile and the test PKI (fixture deploy_make_test_pki):
// legitimate identities exchange samples; a participant without a valid certificate (none at
// all, or one from another CA claiming a legitimate name) matches nothing and receives nothing;
// permissions are enforced per topic and direction (a restricted client cannot read events, a
// controller cannot publish them). Domain ids 164-170.
#include <atomic>
#include <filesystem>
#include <memory>
#include <mutex>
#include <set>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>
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

const std::string kPki = GAITCAST_DEPLOY_TEST_DIR "/test-pki";
const std::string kSecureXml = kPki + "/profiles/secure.xml";
const std::string kIntruderXml = kPki + "/untrusted/intruder.xml";
// Subjects unique to this process: a concurrent run of the same test on this machine (same
// domain, same PKI) then cannot change the counts.
const std::string kLegit = "legit-" + std::to_string(::getpid());
const std::string kForged = "forged-" + std::to_string(::getpid());

/// Counts what a participant learns about others: remote participants (SPDP) and remote
/// endpoints (SEDP, which carries topic and type names). Set right after creation.
class DiscoverySpy : public fdds::DomainParticipantListener {
 public:
  void on_participant_discovery(fdds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status == eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) {
      ++participants;
    }
  }
  // Fast DDS reports the participant's own endpoints here too: only remote ones count.
  void on_subscriber_discovery(fdds::DomainParticipant* self,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    if (info.info.guid().guidPrefix != self->guid().guidPrefix) record(info.info.guid().guidPrefix, info.info.topicName().to_string());
  }
  void on_publisher_discovery(fdds::DomainParticipant* self,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    if (info.info.guid().guidPrefix != self->guid().guidPrefix) record(info.info.guid().guidPrefix, info.info.topicName().to_string());
  }
  std::set<std::string> topics() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return topics_;
  }
  /// Participants whose endpoints were discovered.
  std::set<eprosima::fastrtps::rtps::GuidPrefix_t> endpoint_owners() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return owners_;
  }
  std::atomic<int> participants{0};

 private:
  void record(const eprosima::fastrtps::rtps::GuidPrefix_t& owner, const std::string& topic) {
    std::lock_guard<std::mutex> lock(mutex_);
    owners_.insert(owner);
    topics_.insert(topic);
  }
  mutable std::mutex mutex_;
  std::set<eprosima::fastrtps::rtps::GuidPrefix_t> owners_;
  std::set<std::string> topics_;
};

struct Peer {
  ParticipantPtr participant;
  std::unique_ptr<DiscoverySpy> spy;
  ~Peer() {
    if (participant) participant->get().set_listener(nullptr);
  }
};

std::unique_ptr<Peer> peer(const std::string& file, const std::string& profile,
                           std::uint32_t domain) {
  auto p = std::make_unique<Peer>();
  ParticipantConfig config;
  config.domain_id = domain;
  config.profiles_file = file;
  config.profile = profile;
  config.name = profile.empty() ? "unsecured" : profile;
  config.loopback_transports = LoopbackTransports::kUdp;
  p->participant = Participant::create(config);
  p->spy = std::make_unique<DiscoverySpy>();
  p->participant->get().set_listener(p->spy.get(), fdds::StatusMask::none());
  return p;
}
std::unique_ptr<Peer> secure(const std::string& identity, std::uint32_t domain) {
  return peer(kSecureXml, "gaitcast_secure_" + identity, domain);
}

/// Counts samples of `expected_subject` and of this process's forged subject.
template <class P>
struct Counted {
  std::atomic<int> received{0};
  std::atomic<int> foreign{0};  // forged samples (kForged)
  std::unique_ptr<Reader<P>> reader;
  Counted(const Topic<P>& topic, StreamKind kind, const std::string& expected_subject) {
    reader = std::make_unique<Reader<P>>(topic, kind, [this, expected_subject](typename P::type&& s,
                                                                                 const fdds::SampleInfo&) {
      if (s.subject_id() == expected_subject) ++received;
      if (s.subject_id() == kForged) ++foreign;
    });
  }
};

class Security : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { test::disable_intraprocess_delivery(); }
  void SetUp() override {
    ASSERT_TRUE(std::filesystem::is_regular_file(kSecureXml))
        << kSecureXml << " missing: the deploy_make_test_pki fixture must run first";
  }
};

// Delivery between two authenticated identities; that the samples are encrypted on the wire is
// deploy_secure_wire's check (captured packets, with an unsecured control run).
TEST_F(Security, LegitPairExchangesSamples) {
  auto prediction = secure("prediction", 164);
  auto controller = secure("controller-1", 164);
  Topic<msg::GaitEventsPubSubType> wt(prediction->participant, kGaitEventsTopic);
  Topic<msg::GaitEventsPubSubType> rt(controller->participant, kGaitEventsTopic);
  Counted<msg::GaitEventsPubSubType> in(rt, StreamKind::kEstimate, kLegit);
  Writer<msg::GaitEventsPubSubType> writer(wt, StreamKind::kEstimate);
  ASSERT_TRUE(writer.wait_for_readers(1, 30s)) << "authentication/matching did not complete";
  ASSERT_TRUE(in.reader->wait_for_writers(1, 10s));
  for (std::uint64_t seq = 1; seq <= 20; ++seq) {
    ASSERT_EQ(writer.write(standin::gait_events(kLegit, seq, 100.0, 0)), WriteStatus::kOk);
  }
  EXPECT_TRUE(test::wait_until([&] { return in.received.load() == 20; }, 20s)) << in.received.load();
}

// The service chain's grants, in two tests of three participants each: five secured
// participants starting at once occasionally left one pair unmatched for good in Fast DDS
// 2.9.1 (about 1 run in 40, tests/deploy/README.md); these tests are about the grants.
TEST_F(Security, SensorStreamReachesEstimatorAndRecorder) {
  // encoder-bridge -> joint_state -> estimator, and recorder through a content filter (as
  // `gaitcast record` reads).
  auto bridge = secure("encoder-bridge", 165);
  auto estimator = secure("estimator", 165);
  auto recorder = secure("recorder", 165);
  Topic<msg::JointStatePubSubType> j_bridge(bridge->participant, kJointStateTopic);
  Topic<msg::JointStatePubSubType> j_est(estimator->participant, kJointStateTopic);
  Topic<msg::JointStatePubSubType> j_rec(recorder->participant, kJointStateTopic);
  Counted<msg::JointStatePubSubType> est_in(j_est, StreamKind::kSensor, kLegit);
  std::atomic<int> rec_in{0};
  Reader<msg::JointStatePubSubType> rec_reader(
      j_rec.filtered("gaitcast/joint_state/recorder", "subject_id = %0", {"'" + kLegit + "'"}),
      StreamKind::kSensor, [&](msg::JointState&& js, const fdds::SampleInfo&) {
        if (js.subject_id() == kLegit) ++rec_in;
      });
  Writer<msg::JointStatePubSubType> writer(j_bridge, StreamKind::kSensor);
  ASSERT_TRUE(writer.wait_for_readers(2, 30s)) << writer.matched_readers();
  // Both sides: discovery (and here the crypto token exchange) is asymmetric, and samples
  // that arrive before the reader has matched the writer are dropped.
  ASSERT_TRUE(est_in.reader->wait_for_writers(1, 10s));
  ASSERT_TRUE(rec_reader.wait_for_writers(1, 10s));
  for (std::uint64_t seq = 1; seq <= 30; ++seq) {
    ASSERT_EQ(writer.write(standin::joint_state(kLegit, seq, 100.0, 0)), WriteStatus::kOk);
    std::this_thread::sleep_for(5ms);  // best effort: no burst into a full socket buffer
  }
  // Best effort over loopback at 200 Hz: nearly all arrive; some slack for a busy CI machine.
  EXPECT_TRUE(test::wait_until([&] { return est_in.received >= 25 && rec_in >= 25; }, 10s))
      << est_in.received << " " << rec_in;
}

TEST_F(Security, GaitStateReachesPredictionAndMonitor) {
  auto estimator = secure("estimator", 170);
  auto prediction = secure("prediction", 170);
  auto monitor = secure("monitor", 170);
  Topic<msg::GaitStatePubSubType> s_est(estimator->participant, kGaitStateTopic);
  Topic<msg::GaitStatePubSubType> s_pred(prediction->participant, kGaitStateTopic);
  Topic<msg::GaitStatePubSubType> s_mon(monitor->participant, kGaitStateTopic);
  Counted<msg::GaitStatePubSubType> pred_in(s_pred, StreamKind::kEstimate, kLegit);
  Counted<msg::GaitStatePubSubType> mon_in(s_mon, StreamKind::kEstimate, kLegit);
  Writer<msg::GaitStatePubSubType> writer(s_est, StreamKind::kEstimate);
  ASSERT_TRUE(writer.wait_for_readers(2, 30s)) << writer.matched_readers();
  // Reliable keep-last-8: samples sent before a reader matched would be lost for good.
  ASSERT_TRUE(pred_in.reader->wait_for_writers(1, 10s));
  ASSERT_TRUE(mon_in.reader->wait_for_writers(1, 10s));
  for (std::uint64_t seq = 1; seq <= 30; ++seq) {
    ASSERT_EQ(writer.write(standin::gait_state(kLegit, seq, 100.0, 0)), WriteStatus::kOk);
    std::this_thread::sleep_for(2ms);
  }
  EXPECT_TRUE(test::wait_until([&] { return pred_in.received == 30 && mon_in.received == 30; }, 20s))
      << pred_in.received << " " << mon_in.received;
}

TEST_F(Security, UnsecuredParticipantMatchesNothingAndReceivesNothing) {
  auto prediction = secure("prediction", 166);
  auto controller = secure("controller-1", 166);
  auto plain = peer("", "", 166);   // the project's loopback QoS, no security plugins
  auto forger = peer("", "", 166);  // another one, trying to inject events into the controller
  Topic<msg::GaitEventsPubSubType> wt(prediction->participant, kGaitEventsTopic);
  Topic<msg::GaitEventsPubSubType> rt(controller->participant, kGaitEventsTopic);
  Topic<msg::GaitEventsPubSubType> pt(plain->participant, kGaitEventsTopic);
  Topic<msg::GaitEventsPubSubType> ft(forger->participant, kGaitEventsTopic);
  Counted<msg::GaitEventsPubSubType> legit_in(rt, StreamKind::kEstimate, kLegit);
  Counted<msg::GaitEventsPubSubType> plain_in(pt, StreamKind::kEstimate, kLegit);
  Writer<msg::GaitEventsPubSubType> writer(wt, StreamKind::kEstimate);
  Writer<msg::GaitEventsPubSubType> forged(ft, StreamKind::kEstimate);
  ASSERT_TRUE(writer.wait_for_readers(1, 30s));
  ASSERT_TRUE(legit_in.reader->wait_for_writers(1, 10s));
  // The unsecured pair finds itself (plain DDS): the positive control for "forged" below.
  ASSERT_TRUE(forged.wait_for_readers(1, 10s));
  ASSERT_TRUE(plain_in.reader->wait_for_writers(1, 10s));
  for (std::uint64_t seq = 1; seq <= 20; ++seq) {
    ASSERT_EQ(writer.write(standin::gait_events(kLegit, seq, 100.0, 0)), WriteStatus::kOk);
    forged.write(standin::gait_events(kForged, seq, 100.0, 0));
  }
  ASSERT_TRUE(test::wait_until([&] { return legit_in.received == 20; }, 20s));
  std::this_thread::sleep_for(2s);  // time for anything that would leak to arrive
  EXPECT_EQ(writer.matched_readers(), 1);  // the controller only
  // The two unsecured participants do find each other: that is plain DDS, outside the
  // secured domain. Nothing secured reaches them, and nothing of theirs reaches it.
  EXPECT_EQ(plain_in.reader->matched_writers(), 1);  // the forger only
  EXPECT_EQ(plain_in.received, 0);
  EXPECT_GT(plain_in.foreign, 0) << "the unsecured pair should see its own forged samples";
  EXPECT_EQ(forged.matched_readers(), 1);  // the other unsecured participant only
  EXPECT_EQ(legit_in.foreign, 0) << "a forged sample reached the controller";
  // SPDP announcements are plaintext by design (they start the authentication), so the
  // unsecured participant may learn that participants exist; it must learn no endpoint:
  // topics, types and QoS travel only in the encrypted SEDP.
  using Owners = std::set<eprosima::fastrtps::rtps::GuidPrefix_t>;
  EXPECT_EQ(plain->spy->endpoint_owners(), Owners{forger->participant->get().guid().guidPrefix});
  EXPECT_EQ(forger->spy->endpoint_owners(), Owners{plain->participant->get().guid().guidPrefix});
}

TEST_F(Security, ForgedCertificateFromAnotherCaIsRejected) {
  auto prediction = secure("prediction", 167);
  auto controller = secure("controller-1", 167);
  // Claims CN=controller-1 (which has a grant) with a certificate from an untrusted CA.
  auto intruder = peer(kIntruderXml, "gaitcast_intruder", 167);
  Topic<msg::GaitEventsPubSubType> wt(prediction->participant, kGaitEventsTopic);
  Topic<msg::GaitEventsPubSubType> rt(controller->participant, kGaitEventsTopic);
  Topic<msg::GaitEventsPubSubType> it(intruder->participant, kGaitEventsTopic);
  Counted<msg::GaitEventsPubSubType> legit_in(rt, StreamKind::kEstimate, kLegit);
  Counted<msg::GaitEventsPubSubType> intruder_in(it, StreamKind::kEstimate, kLegit);
  Writer<msg::GaitEventsPubSubType> writer(wt, StreamKind::kEstimate);
  ASSERT_TRUE(writer.wait_for_readers(1, 30s));
  ASSERT_TRUE(legit_in.reader->wait_for_writers(1, 10s));
  for (std::uint64_t seq = 1; seq <= 20; ++seq) {
    ASSERT_EQ(writer.write(standin::gait_events(kLegit, seq, 100.0, 0)), WriteStatus::kOk);
  }
  ASSERT_TRUE(test::wait_until([&] { return legit_in.received == 20; }, 20s));
  std::this_thread::sleep_for(2s);
  EXPECT_EQ(writer.matched_readers(), 1);
  EXPECT_EQ(intruder_in.reader->matched_writers(), 0);
  EXPECT_EQ(intruder_in.received + intruder_in.foreign, 0);
  EXPECT_TRUE(intruder->spy->topics().empty());
}

TEST_F(Security, RestrictedClientCannotReadEvents) {
  auto prediction = secure("prediction", 168);
  auto monitor = secure("monitor", 168);
  Topic<msg::GaitEventsPubSubType> wt(prediction->participant, kGaitEventsTopic);
  Topic<msg::GaitEventsPubSubType> mt(monitor->participant, kGaitEventsTopic);
  // Access control refuses the events reader locally ("topic not found in allow rule")...
  EXPECT_THROW(Reader<msg::GaitEventsPubSubType>(mt, StreamKind::kEstimate,
                                                 [](msg::GaitEvents&&, const fdds::SampleInfo&) {}),
               DdsError);
  // ...while the same two identities, authenticated to each other, exchange what the monitor
  // is granted (service_status): the refusal is the grant, not a failed handshake.
  Topic<msg::ServiceStatusPubSubType> st_w(prediction->participant, kServiceStatusTopic);
  Topic<msg::ServiceStatusPubSubType> st_r(monitor->participant, kServiceStatusTopic);
  std::atomic<int> statuses{0};
  Reader<msg::ServiceStatusPubSubType> status_in(st_r, StreamKind::kStatus,
                                                 [&](msg::ServiceStatus&&, const fdds::SampleInfo&) { ++statuses; });
  Writer<msg::ServiceStatusPubSubType> status_out(st_w, StreamKind::kStatus);
  ASSERT_TRUE(status_out.wait_for_readers(1, 30s)) << "the monitor never matched the status writer";
  msg::ServiceStatus st;
  st.service("prediction");
  st.instance("main");
  ASSERT_EQ(status_out.write(st), WriteStatus::kOk);
  EXPECT_TRUE(test::wait_until([&] { return statuses.load() >= 1; }, 10s));
  // With discovery between them complete, the events writer has no reader to match.
  Writer<msg::GaitEventsPubSubType> writer(wt, StreamKind::kEstimate);
  EXPECT_EQ(writer.matched_readers(), 0);
}

TEST_F(Security, ControllerCannotPublishEvents) {
  // A controller may read events but never inject them (nor joint states).
  auto controller = secure("controller-1", 169);
  Topic<msg::GaitEventsPubSubType> events(controller->participant, kGaitEventsTopic);
  Topic<msg::JointStatePubSubType> joints(controller->participant, kJointStateTopic);
  EXPECT_THROW(Writer<msg::GaitEventsPubSubType>(events, StreamKind::kEstimate), DdsError);
  EXPECT_THROW(Writer<msg::JointStatePubSubType>(joints, StreamKind::kSensor), DdsError);
  // What it is granted works.
  EXPECT_NO_THROW(Reader<msg::GaitEventsPubSubType>(events, StreamKind::kEstimate,
                                                    [](msg::GaitEvents&&, const fdds::SampleInfo&) {}));
}

}  // namespace
}  // namespace gaitcast::dds

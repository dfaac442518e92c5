// deploy/profiles/local.xml and the QoS built in code (common/dds/endpoint_qos.cpp) agree for
// every kind of topic, and profile mistakes are refused with a message naming them.
#include <gtest/gtest.h>

#include "dds/endpoint_qos.hpp"
#include "dds/participant.hpp"

namespace gaitcast::dds {
namespace {

const std::string kLocalXml = GAITCAST_SOURCE_DIR "/deploy/profiles/local.xml";
constexpr StreamKind kAllKinds[] = {StreamKind::kSensor, StreamKind::kEstimate,
                                    StreamKind::kRequest, StreamKind::kReply, StreamKind::kStatus, StreamKind::kEvent};

ParticipantPtr local_xml_participant() {
  ParticipantConfig config;
  config.domain_id = 150;
  config.profiles_file = kLocalXml;
  config.profile = "gaitcast_local";
  return Participant::create(config);
}

TEST(Profiles, XmlWriterQosEqualsCodeForEveryKind) {
  auto participant = local_xml_participant();
  for (StreamKind kind : kAllKinds) {
    SCOPED_TRACE(to_string(kind));
    QosSource source;
    const auto xml = resolve_writer_qos(*participant, kind, "", &source);
    const auto code = code_writer_qos(kind);
    EXPECT_EQ(source.description, "XML profile " + writer_profile_name(kind));
    EXPECT_EQ(xml.reliability().kind, code.reliability().kind);
    EXPECT_EQ(xml.durability().kind, code.durability().kind);
    EXPECT_EQ(xml.history().kind, code.history().kind);
    EXPECT_EQ(xml.history().depth, code.history().depth);
    EXPECT_EQ(xml.publish_mode().kind, code.publish_mode().kind);
    EXPECT_EQ(xml.data_sharing().kind(), code.data_sharing().kind());
    EXPECT_EQ(xml.reliable_writer_qos().times.heartbeatPeriod,
              code.reliable_writer_qos().times.heartbeatPeriod);
  }
}

TEST(Profiles, XmlReaderQosEqualsCodeForEveryKind) {
  auto participant = local_xml_participant();
  for (StreamKind kind : kAllKinds) {
    SCOPED_TRACE(to_string(kind));
    const auto xml = resolve_reader_qos(*participant, kind, "");
    const auto code = code_reader_qos(kind);
    EXPECT_EQ(xml.reliability().kind, code.reliability().kind);
    EXPECT_EQ(xml.durability().kind, code.durability().kind);
    EXPECT_EQ(xml.history().kind, code.history().kind);
    EXPECT_EQ(xml.history().depth, code.history().depth);
    EXPECT_EQ(xml.data_sharing().kind(), code.data_sharing().kind());
  }
}

TEST(Profiles, MistakesAreRefusedWithTheirName) {
  ParticipantConfig config;
  config.domain_id = 150;
  config.profiles_file = kLocalXml;
  config.profile = "no_such_profile";
  try {
    Participant::create(config);
    FAIL() << "unknown profile accepted";
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_profile"), std::string::npos) << e.what();
  }
  config.profiles_file = "/nonexistent/profiles.xml";
  config.profile = "gaitcast_local";
  EXPECT_THROW(Participant::create(config), DdsError);

  auto participant = local_xml_participant();
  EXPECT_THROW(resolve_writer_qos(*participant, StreamKind::kSensor, "no_such_writer"), DdsError);
}

}  // namespace
}  // namespace gaitcast::dds

// IDL bounds: an oversized sample cannot be written through Writer<T>, a foreign writer's
// oversized sample is dropped by Reader<T>, and the checks match the IDL.
#include <gtest/gtest.h>

#include <atomic>
#include <set>
#include <tuple>

#include <gaitcastPubSubTypes.h>
#include <gaitcastTypeObject.h>

#include "dds/message_bounds.hpp"
#include "dds/reader.hpp"
#include "dds/writer.hpp"
#include "dds_test_support.hpp"

namespace gaitcast::dds {
namespace {

using namespace std::chrono_literals;
namespace types = eprosima::fastrtps::types;

const std::string kOver32(kMaxIdLength + 1, 'x');

TEST(MessageBounds, WriterRefusesEveryOversizedMemberAndAcceptsTheBound) {
  auto participant = test::make_participant(143, "bounds-writer");

  Topic<msg::JointStatePubSubType> js_topic(participant, "gaitcast/test/bounds_js");
  Writer<msg::JointStatePubSubType> js_writer(js_topic, StreamKind::kSensor);
  msg::JointState js;
  js.subject_id(std::string(32, 'x'));
  EXPECT_EQ(js_writer.write(js), WriteStatus::kOk);
  // Bounded strings are fixed_string<N> in the generated C++: assignment truncates silently
  // (so ids must be validated before they are assigned; see kMaxIdLength).
  js.subject_id(kOver32);
  EXPECT_EQ(js.subject_id().size(), kMaxIdLength);
  EXPECT_EQ(js_writer.write(js), WriteStatus::kOk);
  EXPECT_EQ(js_writer.counters().written, 2u);

  Topic<msg::GaitStatePubSubType> gs_topic(participant, "gaitcast/test/bounds_gs");
  Writer<msg::GaitStatePubSubType> gs_writer(gs_topic, StreamKind::kEstimate);
  msg::GaitState gs;
  gs.x_star(std::vector<double>(msg::MAX_MODES, 0.0));
  gs.model_id(std::string(64, 'm'));
  EXPECT_EQ(gs_writer.write(gs), WriteStatus::kOk);
  gs.x_star().push_back(0.0);
  EXPECT_EQ(gs_writer.write(gs), WriteStatus::kOutOfBounds);
  EXPECT_STREQ(bounds_violation(gs), "GaitState.x_star");
  EXPECT_EQ(gs_writer.counters().out_of_bounds, 1u);
  gs.x_star().pop_back();
  gs.x_star_std(std::vector<double>(msg::MAX_MODES + 1, 1.0));
  EXPECT_EQ(gs_writer.write(gs), WriteStatus::kOutOfBounds);
  gs.x_star_std(std::vector<double>(msg::MAX_MODES, 1.0));
  gs.covariance(std::vector<double>(msg::MAX_COVARIANCE, 0.0));
  EXPECT_EQ(gs_writer.write(gs), WriteStatus::kOk);
  gs.covariance().push_back(0.0);
  EXPECT_EQ(gs_writer.write(gs), WriteStatus::kOutOfBounds);
  EXPECT_STREQ(bounds_violation(gs), "GaitState.covariance");

  Topic<msg::HorizonRequestPubSubType> rq_topic(participant, "gaitcast/test/bounds_rq");
  Writer<msg::HorizonRequestPubSubType> rq_writer(rq_topic, StreamKind::kRequest);
  msg::HorizonRequest rq;
  rq.horizons_s(std::vector<double>(msg::MAX_HORIZONS, 0.1));
  EXPECT_EQ(rq_writer.write(rq), WriteStatus::kOk);
  rq.horizons_s().push_back(0.1);
  EXPECT_EQ(rq_writer.write(rq), WriteStatus::kOutOfBounds);
  EXPECT_STREQ(bounds_violation(rq), "HorizonRequest.horizons_s");

  Topic<msg::HorizonReplyPubSubType> rp_topic(participant, "gaitcast/test/bounds_rp");
  Writer<msg::HorizonReplyPubSubType> rp_writer(rp_topic, StreamKind::kReply);
  msg::HorizonReply rp;
  rp.predictions(std::vector<msg::HorizonPrediction>(msg::MAX_HORIZONS + 1));
  EXPECT_EQ(rp_writer.write(rp), WriteStatus::kOutOfBounds);

  Topic<msg::ServiceStatusPubSubType> st_topic(participant, "gaitcast/test/bounds_st");
  Writer<msg::ServiceStatusPubSubType> st_writer(st_topic, StreamKind::kStatus);
  msg::ServiceStatus st;
  st.rejected_by_reason(std::vector<msg::RejectCount>(msg::MAX_REASONS + 1));
  EXPECT_EQ(st_writer.write(st), WriteStatus::kOutOfBounds);
  st.rejected_by_reason(std::vector<msg::RejectCount>(msg::MAX_REASONS));
  EXPECT_EQ(st_writer.write(st), WriteStatus::kOk);
}

// The reason Writer<T>/Reader<T> check sequence bounds at all: fastddsgen 2.3's generated
// code does not (only strings, being fixed_string<N>, cannot exceed). A raw DataWriter sends 65 horizons in a sequence<double, 64> without complaint. If this
// test starts failing after an upgrade, the generated code enforces bounds itself.
TEST(MessageBounds, GeneratedCodeDoesNotEnforceBoundsSoReaderDropsForeignOversizedSamples) {
  test::disable_intraprocess_delivery();
  auto foreign = test::make_participant(144, "bounds-foreign");
  auto ours = test::make_participant(144, "bounds-ours");
  Topic<msg::HorizonRequestPubSubType> foreign_topic(foreign, "gaitcast/test/bounds_foreign");
  Topic<msg::HorizonRequestPubSubType> our_topic(ours, "gaitcast/test/bounds_foreign");

  std::atomic<int> delivered{0};
  Reader<msg::HorizonRequestPubSubType> reader(
      our_topic, StreamKind::kRequest,
      [&](msg::HorizonRequest&&, const fdds::SampleInfo&) { ++delivered; });
  Writer<msg::HorizonRequestPubSubType> writer(foreign_topic, StreamKind::kRequest);
  ASSERT_TRUE(writer.wait_for_readers(1, 10s));

  msg::HorizonRequest oversized;
  oversized.horizons_s(std::vector<double>(msg::MAX_HORIZONS + 1, 0.25));
  EXPECT_TRUE(writer.get().write(&oversized)) << "raw DataWriter refused it: bounds now enforced?";
  ASSERT_TRUE(test::wait_until([&] { return reader.counters().out_of_bounds == 1; }, 5s));
  EXPECT_EQ(delivered.load(), 0);

  msg::HorizonRequest fine;
  fine.horizons_s({0.1});
  EXPECT_EQ(writer.write(fine), WriteStatus::kOk);
  ASSERT_TRUE(test::wait_until([&] { return delivered.load() == 1; }, 5s));
  EXPECT_EQ(reader.counters().received, 1u);
}

// Every bounded string/sequence member in the generated TypeObjects (i.e. in the IDL) is
// checked by message_bounds.cpp with the same bound, and nothing else is.
using Bound = std::tuple<std::string, std::string, std::uint32_t>;

void collect_bounds(const std::string& type_name, const types::TypeObject* object,
                    std::set<Bound>& out) {
  ASSERT_NE(object, nullptr) << type_name;
  for (const auto& member : object->complete().struct_type().member_seq()) {
    const types::TypeIdentifier& id = member.common().member_type_id();
    const std::string name = member.detail().name();
    switch (id._d()) {
      case types::TI_STRING8_SMALL: out.emplace(type_name, name, id.string_sdefn().bound()); break;
      case types::TI_STRING8_LARGE: out.emplace(type_name, name, id.string_ldefn().bound()); break;
      case types::TI_PLAIN_SEQUENCE_SMALL: out.emplace(type_name, name, id.seq_sdefn().bound()); break;
      case types::TI_PLAIN_SEQUENCE_LARGE: out.emplace(type_name, name, id.seq_ldefn().bound()); break;
      default: break;
    }
  }
}

TEST(MessageBounds, ChecksMatchTheBoundsInTheIdl) {
  msg::JointState make_types_registered;
  std::set<Bound> idl;
  collect_bounds("JointState", msg::GetCompleteJointStateObject(), idl);
  collect_bounds("GaitState", msg::GetCompleteGaitStateObject(), idl);
  collect_bounds("EventPrediction", msg::GetCompleteEventPredictionObject(), idl);
  collect_bounds("LegEvents", msg::GetCompleteLegEventsObject(), idl);
  collect_bounds("GaitEvents", msg::GetCompleteGaitEventsObject(), idl);
  collect_bounds("SensedGaitEvent", msg::GetCompleteSensedGaitEventObject(), idl);
  collect_bounds("HorizonRequest", msg::GetCompleteHorizonRequestObject(), idl);
  collect_bounds("HorizonPrediction", msg::GetCompleteHorizonPredictionObject(), idl);
  collect_bounds("HorizonReply", msg::GetCompleteHorizonReplyObject(), idl);
  collect_bounds("RejectCount", msg::GetCompleteRejectCountObject(), idl);
  collect_bounds("ServiceStatus", msg::GetCompleteServiceStatusObject(), idl);

  std::set<Bound> checked;
  for (const auto& b : checked_bounds()) {
    checked.emplace(std::string(b.type), std::string(b.member), b.bound);
  }
  for (const auto& b : idl) {
    EXPECT_TRUE(checked.count(b)) << std::get<0>(b) << "." << std::get<1>(b) << " (bound "
                                  << std::get<2>(b) << ") is not checked by message_bounds.cpp";
  }
  for (const auto& b : checked) {
    EXPECT_TRUE(idl.count(b)) << std::get<0>(b) << "." << std::get<1>(b) << " (bound "
                              << std::get<2>(b) << ") is checked but not in the IDL";
  }
}

}  // namespace
}  // namespace gaitcast::dds

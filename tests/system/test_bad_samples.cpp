// One test per class of bad JointState: the estimator rejects it, counts it under its reason in
// ServiceStatus, stays up and keeps estimating from the good samples around it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <cstring>
#include <thread>

#include <fastdds/dds/topic/TopicDataType.hpp>

#include "dds/topic_names.hpp"
#include "joint_injector.hpp"
#include "system_support.hpp"

namespace gaitcast::system_test {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

class BadSamples : public ::testing::Test {
 protected:
  void start(int domain, std::vector<std::string> extra = {}) {
    launch_ = std::make_unique<Launcher>(domain, "bad");
    observer_ = std::make_unique<Observer>(domain);
    estimator_ = launch_->estimator(std::move(extra));
    injector_ = std::make_unique<JointInjector>(observer_->participant());
    ASSERT_TRUE(injector_->wait_for_estimator(10s)) << estimator_->log();
    ASSERT_TRUE(observer_->wait_for_state_writer(10s));
    std::this_thread::sleep_for(200ms);
  }
  /// Waits for a status sample in which `reason` reached `count`.
  bool reason_reaches(const std::string& reason, std::uint64_t count) {
    return wait_until([&] { return observer_->reason_count("estimator", reason) >= count; }, 5s);
  }
  std::size_t states_after(std::uint64_t joint_seq) {
    std::size_t n = 0;
    for (const auto& s : observer_->states()) n += s.joint_seq() > joint_seq && !s.bridging_gap() ? 1 : 0;
    return n;
  }
  void TearDown() override {
    if (!estimator_) return;
    EXPECT_TRUE(estimator_->running()) << "the estimator died:\n" << estimator_->log();
    estimator_->signal(SIGTERM);
    EXPECT_EQ(estimator_->wait(10s), std::optional<int>(0)) << estimator_->log();
  }
  /// The estimator's total of rejected samples.
  std::uint64_t rejected() {
    auto s = observer_->status("estimator");
    return s ? s->rejected() : 0;
  }

  std::unique_ptr<Launcher> launch_;
  std::unique_ptr<Observer> observer_;
  std::unique_ptr<Process> estimator_;
  std::unique_ptr<JointInjector> injector_;
};

TEST_F(BadSamples, NanVelocityInAValidChannelIsRejectedAsNonFinite) {
  start(182);
  injector_->publish_good(80);
  for (int i = 0; i < 3; ++i) {
    msg::JointState bad = injector_->next();
    bad.velocity_rad_s()[1] = kNaN;
    injector_->publish(bad);
  }
  const std::uint64_t after = injector_->last().seq();
  injector_->publish_good(30);
  ASSERT_TRUE(reason_reaches("non_finite", 3)) << estimator_->log();
  EXPECT_EQ(observer_->reason_count("estimator", "non_finite"), 3u);
  EXPECT_EQ(rejected(), 3u);
  EXPECT_GE(states_after(after), 25u);
  // The NaN never reaches a published state.
  for (const auto& s : observer_->states()) ASSERT_TRUE(std::isfinite(s.v_hz()) && std::isfinite(s.s_l()));
}

TEST_F(BadSamples, InfAngleMarkedValidIsRejectedButAnInvalidNanChannelIsNot) {
  start(183);
  injector_->publish_good(40);
  msg::JointState bad = injector_->next();
  bad.angle_rad()[4] = std::numeric_limits<double>::infinity();
  injector_->publish(bad);
  msg::JointState flagged = injector_->next();  // NaN, but flagged invalid: fine
  flagged.velocity_rad_s()[2] = kNaN;
  flagged.velocity_valid()[2] = false;
  injector_->publish(flagged);
  injector_->publish_good(20);
  ASSERT_TRUE(reason_reaches("non_finite", 1));
  // A status that has received all 62 samples (40 + 2 + 20) has counted every rejection among
  // them: the flagged sample must not be one.
  ASSERT_TRUE(observer_->wait_status("estimator", "main", [](const auto& s) { return s.received() >= 62; }, 5s));
  EXPECT_EQ(rejected(), 1u);
}

TEST_F(BadSamples, NoValidVelocityChannelIsRejected) {
  start(184);
  injector_->publish_good(40);
  msg::JointState bad = injector_->next();
  bad.velocity_valid().fill(false);
  injector_->publish(bad);
  injector_->publish_good(20);
  ASSERT_TRUE(reason_reaches("no_valid_channel", 1));
  EXPECT_EQ(rejected(), 1u);
}

TEST_F(BadSamples, DuplicatesBySeqAreRejected) {
  start(185);
  injector_->publish_good(40);
  injector_->publish(injector_->last());
  msg::JointState same_seq_new_time = injector_->last();
  same_seq_new_time.stamp_ns(same_seq_new_time.stamp_ns() + 3'000'000);
  injector_->publish(same_seq_new_time);
  injector_->publish_good(20);
  ASSERT_TRUE(reason_reaches("duplicate", 2));
  EXPECT_EQ(rejected(), 2u);
}

TEST_F(BadSamples, AnOlderSampleIsRejectedAsOutOfOrder) {
  start(186);
  injector_->publish_good(40);
  msg::JointState old = injector_->last();
  old.seq(old.seq() - 5);
  old.stamp_ns(old.stamp_ns() - 5 * injector_->period_ns());
  injector_->publish(old);
  injector_->publish_good(20);
  ASSERT_TRUE(reason_reaches("out_of_order", 1));
  EXPECT_EQ(rejected(), 1u);
}

TEST_F(BadSamples, TimeGoingBackwardsIsRejectedAndLeavesAGap) {
  start(187);
  injector_->publish_good(40);
  msg::JointState bad = injector_->next();
  bad.stamp_ns(bad.stamp_ns() - 3 * injector_->period_ns());  // seq +1, time -2 periods
  injector_->publish(bad);
  injector_->publish_good(20);
  ASSERT_TRUE(reason_reaches("time_backwards", 1));
  EXPECT_EQ(rejected(), 1u);
  ASSERT_TRUE(observer_->wait_status("estimator", "main", [](const auto& s) { return s.gaps() >= 1; }, 3s));
  EXPECT_EQ(observer_->status("estimator")->missing(), 1u);  // the refused one
}

TEST_F(BadSamples, AGapIsCountedAndBridgedByPredictionUntilTheEstimatorRelocks) {
  start(188);
  injector_->publish_good(150);  // locked after ~0.7 s
  for (int i = 0; i < 20; ++i) {  // 200 ms never published
    injector_->next();
    std::this_thread::sleep_for(10ms);
  }
  const std::uint64_t last_before = injector_->last().seq() - 20;
  injector_->publish_good(100);
  ASSERT_TRUE(observer_->wait_status("estimator", "main", [](const auto& s) { return s.gaps() >= 1; }, 3s));
  auto status = observer_->status("estimator");
  EXPECT_EQ(status->gaps(), 1u);
  EXPECT_EQ(status->missing(), 20u);
  EXPECT_EQ(status->rejected(), 0u);
  int bridged = 0, locked_after = 0;
  for (const auto& s : observer_->states()) {
    if (s.bridging_gap()) {
      // (A loaded test host may delay a sample past estimator.gap_after_s elsewhere, too.)
      bridged += s.joint_seq() == last_before ? 1 : 0;
      EXPECT_FALSE(s.locked());
    } else if (s.joint_seq() > last_before + 20 && s.locked()) {
      ++locked_after;
    }
  }
  EXPECT_GE(bridged, 10) << "about one predicted state per period of the 200 ms gap, from the sample before it";
  EXPECT_GE(locked_after, 80) << "a 0.2 s gap is below gap_reset_s: tracking continues";
}

TEST_F(BadSamples, AnEmptySubjectIdIsRejected) {
  start(189);
  injector_->publish_good(20);
  msg::JointState bad = injector_->next();
  bad.subject_id("");
  injector_->publish(bad);
  injector_->publish_good(10);
  ASSERT_TRUE(reason_reaches("bad_id", 1));
}

TEST_F(BadSamples, SubjectsBeyondTheLimitAreRejected) {
  start(190, {"--set", "estimator.max_subjects=1"});
  injector_->publish_good(20);
  JointInjector other(test_participant(190), "synth02");
  ASSERT_TRUE(other.wait_for_estimator(10s));
  for (int i = 0; i < 5; ++i) other.publish(other.next());
  injector_->publish_good(20);
  ASSERT_TRUE(reason_reaches("subject_limit", 5));
  EXPECT_EQ(observer_->status("estimator")->subjects(), 1u);
}

// A foreign application's type registered under our type name but with a different (short)
// layout: it matches by name (no type information is exchanged), and its payload cannot be
// deserialized as a JointState.
class ShortForeignType : public eprosima::fastdds::dds::TopicDataType {
 public:
  ShortForeignType() {
    setName("gaitcast::msg::JointState");
    m_typeSize = 16;
    m_isGetKeyDefined = true;  // keyed like JointState, or the topics would not match
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    payload->encapsulation = CDR_LE;
    payload->data[0] = 0;
    payload->data[1] = 1;  // CDR little endian
    payload->data[2] = payload->data[3] = 0;
    std::memcpy(payload->data + 4, data, 8);
    payload->length = 12;
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t*, void*) override { return false; }
  std::function<uint32_t()> getSerializedSizeProvider(void*) override { return [] { return 16u; }; }
  void* createData() override { return new std::uint64_t(0); }
  void deleteData(void* data) override { delete static_cast<std::uint64_t*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool) override {
    std::memset(handle->value, 0x42, sizeof handle->value);
    return true;
  }
};

TEST_F(BadSamples, AForeignTypeWithOurTypeNameIsRejectedAsMalformed) {
  start(191);
  injector_->publish_good(20);
  auto foreign = test_participant(191);
  namespace fdds = eprosima::fastdds::dds;
  fdds::TypeSupport type(new ShortForeignType());
  type->auto_fill_type_information(false);
  type->auto_fill_type_object(false);
  ASSERT_EQ(type.register_type(&foreign->get()), eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  fdds::Topic* topic = foreign->get().create_topic(dds::kJointStateTopic, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  ASSERT_NE(topic, nullptr);
  fdds::DataWriterQos qos = dds::code_writer_qos(dds::StreamKind::kSensor);
  fdds::DataWriter* writer = foreign->publisher().create_datawriter(topic, qos);
  ASSERT_NE(writer, nullptr);
  ASSERT_TRUE(wait_until([&] {
    fdds::PublicationMatchedStatus st;
    writer->get_publication_matched_status(st);
    return st.current_count >= 1;
  }, 10s));
  std::uint64_t junk = 0x4242424242424242ull;
  // Best effort, and discovery is asymmetric: this writer can have matched the estimator's
  // reader before that reader knows the writer, and a sample sent then is dropped unseen (a
  // fresh-clone run lost all of a single burst of 3). So send one every 100 ms until the
  // status (1 Hz) shows the count.
  int sent = 0;
  const bool counted = wait_until(
      [&] {
        if (sent++ % 10 == 0) writer->write(&junk);
        return observer_->reason_count("estimator", "malformed") >= 1;
      },
      10s);
  injector_->publish_good(20);
  foreign->publisher().delete_datawriter(writer);
  foreign->get().delete_topic(topic);
  EXPECT_TRUE(counted) << "the short payload should be counted as malformed";
  EXPECT_GE(states_after(injector_->last().seq() - 15), 10u);
}

TEST_F(BadSamples, ADifferentTypeOnTheTopicNameNeverMatches) {
  start(192);
  auto foreign = test_participant(192);
  dds::Topic<msg::GaitStatePubSubType> wrong(foreign, dds::kJointStateTopic);
  dds::Writer<msg::GaitStatePubSubType> writer(wrong, dds::StreamKind::kSensor);
  injector_->publish_good(100);
  EXPECT_EQ(writer.matched_readers(), 0) << "a GaitState writer on joint_state must not match the estimator";
  msg::GaitState s;
  s.subject_id("synth01");
  writer.write(s);
  injector_->publish_good(20);
  EXPECT_EQ(rejected(), 0u);
  EXPECT_GE(states_after(injector_->last().seq() - 15), 10u);
}

}  // namespace
}  // namespace gaitcast::system_test

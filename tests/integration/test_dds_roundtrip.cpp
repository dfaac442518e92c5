// A sample published on loopback arrives with every field intact (through the transport:
// intraprocess delivery is off, so it is serialized, sent and deserialized).
#include <gtest/gtest.h>

#include <mutex>
#include <optional>

#include <gaitcastPubSubTypes.h>

#include "dds/reader.hpp"
#include "dds/topic_names.hpp"
#include "dds/writer.hpp"
#include "dds_test_support.hpp"

namespace gaitcast::dds {
namespace {

using namespace std::chrono_literals;

msg::JointState full_joint_state() {
  msg::JointState s;
  s.subject_id(std::string(32, 'j'));  // at the bound
  s.seq(0xFEDCBA9876543210ULL);
  s.stamp_ns(-1234567890123LL);
  s.wall_stamp_ns(1702450000123456789LL);
  s.publish_mono_ns(987654321012LL);
  for (int c = 0; c < 6; ++c) {
    s.angle_rad()[c] = 0.1 * (c + 1) - 0.35;
    s.velocity_rad_s()[c] = -1.5 + 0.7 * c;
    s.angle_valid()[c] = (c % 2) == 0;
    s.velocity_valid()[c] = (c % 3) != 1;
  }
  return s;
}

msg::GaitState full_gait_state() {
  msg::GaitState s;
  s.subject_id("subject-7");
  s.seq(42);
  s.stamp_ns(1'000'000'123);
  s.model_id(std::string(64, 'm'));
  s.v_hz(0.93);
  s.s_l(12.25);
  s.s_r(11.75);
  for (int i = 0; i < msg::MAX_MODES; ++i) {
    s.x_star().push_back(0.01 * i - 0.1);
    s.x_star_std().push_back(0.5 + 0.001 * i);
  }
  for (int i = 0; i < msg::MAX_COVARIANCE; ++i) s.covariance().push_back(1e-4 * i - 0.02);
  s.mode(msg::ESTIMATOR_TRACKING);
  s.nis_window_per_dof(1.1);
  s.conforming(true);
  s.solver_status(msg::SOLVER_ROUNDOFF_LIMITED);
  s.solver_code(-4);
  s.cost(3.5e-2);
  s.iterations(17);
  s.nis(5.9);
  s.nis_dof(6);
  s.compute_ns(1'800'000);
  s.locked(true);
  s.bridging_gap(true);
  return s;
}

template <class P>
std::optional<typename P::type> publish_and_receive(std::uint32_t domain,
                                                    const typename P::type& sample) {
  test::disable_intraprocess_delivery();
  auto publisher_side = test::make_participant(domain, "roundtrip-pub");
  auto subscriber_side = test::make_participant(domain, "roundtrip-sub");
  Topic<P> pub_topic(publisher_side, "gaitcast/test/roundtrip");
  Topic<P> sub_topic(subscriber_side, "gaitcast/test/roundtrip");

  std::mutex mutex;
  std::optional<typename P::type> received;
  Reader<P> reader(sub_topic, StreamKind::kEstimate,
                   [&](typename P::type&& s, const fdds::SampleInfo&) {
                     std::lock_guard<std::mutex> lock(mutex);
                     received = std::move(s);
                   });
  Writer<P> writer(pub_topic, StreamKind::kEstimate);
  if (!writer.wait_for_readers(1, 10s)) return std::nullopt;
  if (writer.write(sample) != WriteStatus::kOk) return std::nullopt;
  test::wait_until([&] { std::lock_guard<std::mutex> l(mutex); return received.has_value(); }, 5s);
  std::lock_guard<std::mutex> lock(mutex);
  return received;
}

TEST(DdsRoundTrip, JointStateArrivesWithAllFieldsIntact) {
  const msg::JointState sent = full_joint_state();
  const auto got = publish_and_receive<msg::JointStatePubSubType>(140, sent);
  ASSERT_TRUE(got.has_value()) << "no JointState received within the timeout";
  EXPECT_EQ(got->subject_id(), sent.subject_id());
  EXPECT_EQ(got->seq(), sent.seq());
  EXPECT_EQ(got->stamp_ns(), sent.stamp_ns());
  EXPECT_EQ(got->wall_stamp_ns(), sent.wall_stamp_ns());
  EXPECT_EQ(got->publish_mono_ns(), sent.publish_mono_ns());
  EXPECT_EQ(got->angle_rad(), sent.angle_rad());  // bitwise-equal doubles
  EXPECT_EQ(got->velocity_rad_s(), sent.velocity_rad_s());
  EXPECT_EQ(got->angle_valid(), sent.angle_valid());
  EXPECT_EQ(got->velocity_valid(), sent.velocity_valid());
  EXPECT_TRUE(*got == sent);
}

TEST(DdsRoundTrip, GaitStateWithFullSequencesArrivesIntact) {
  const msg::GaitState sent = full_gait_state();
  const auto got = publish_and_receive<msg::GaitStatePubSubType>(141, sent);
  ASSERT_TRUE(got.has_value()) << "no GaitState received within the timeout";
  EXPECT_EQ(got->x_star(), sent.x_star());
  EXPECT_EQ(got->covariance(), sent.covariance());
  EXPECT_EQ(got->model_id(), sent.model_id());
  EXPECT_EQ(got->solver_status(), msg::SOLVER_ROUNDOFF_LIMITED);
  EXPECT_TRUE(*got == sent);
}

}  // namespace
}  // namespace gaitcast::dds

// The prediction service against hostile or unusual input: GaitStates with wrong sizes, NaN,
// another model, oversized sequences, duplicates; horizon requests that cannot be answered;
// and the reply statuses stale / no estimate yet / unknown subject. Each bad input is counted
// under its reason and the service keeps answering.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <thread>

#include "runtime/clock.hpp"
#include "svc/conversions.hpp"
#include "svc/model_file.hpp"
#include "dds/topic_names.hpp"
#include "dds/writer.hpp"
#include "system_support.hpp"

namespace gaitcast::system_test {
namespace {

class PredictionInputs : public ::testing::Test {
 protected:
  void start(int domain, std::vector<std::string> extra = {}) {
    launch_ = std::make_unique<Launcher>(domain, "pred");
    observer_ = std::make_unique<Observer>(domain);
    prediction_ = launch_->prediction(std::move(extra));
    foreign_ = test_participant(domain, "fake-estimator");
    topic_ = std::make_unique<dds::Topic<msg::GaitStatePubSubType>>(foreign_, dds::kGaitStateTopic);
    writer_ = std::make_unique<dds::Writer<msg::GaitStatePubSubType>>(*topic_, dds::StreamKind::kEstimate);
    ASSERT_TRUE(writer_->wait_for_readers(1, 10s)) << prediction_->log();
    ASSERT_TRUE(observer_->wait_for_prediction_service(10s));
    ASSERT_TRUE(observer_->wait_for_events_writer(10s));
    model_ = svc::load_model_file(model_path(), "test");
    // The writer sees the service's reader before the reader sees the writer, and a volatile
    // reader drops what arrives before that: make sure the path works before the test starts.
    expect_still_serving();
  }
  void TearDown() override {
    if (!prediction_) return;
    EXPECT_TRUE(prediction_->running()) << "the prediction service died:\n" << prediction_->log();
    prediction_->signal(SIGTERM);
    EXPECT_EQ(prediction_->wait(10s), std::optional<int>(0)) << prediction_->log();
  }
  /// A plausible locked state of subject s1.
  msg::GaitState good_state(const std::string& subject = "s1") {
    const int n = state_size(model_.model->modes());
    GaitEstimate est;
    est.mode = EstimatorMode::Tracking;
    est.x = Eigen::VectorXd::Zero(n);
    est.x(kIdxV) = 0.9;
    est.x(kIdxSl) = 3.25;
    est.x(kIdxDs) = 0.5;
    est.P = 1e-4 * Eigen::MatrixXd::Identity(n, n);
    est.status = SolverStatus::FtolReached;
    msg::GaitState m;
    m.subject_id(subject);
    m.model_id(model_.id);
    svc::StateMeta meta;
    meta.seq = ++seq_;
    meta.joint_seq = seq_;
    meta.stamp_ns = runtime::mono_ns();
    svc::to_msg(est, Vector6::Constant(0.1), 0x3f, meta, m);
    m.publish_mono_ns(runtime::mono_ns());
    return m;
  }
  bool reason_reaches(const std::string& reason, std::uint64_t count) {
    return wait_until([&] { return observer_->reason_count("prediction", reason) >= count; }, 5s);
  }
  std::size_t events_with_seq(std::uint64_t seq) const {
    std::size_t n = 0;
    for (const auto& e : observer_->events("s1")) n += e.state_seq() == seq ? 1u : 0u;
    return n;
  }
  /// The service still answers with predictions from a fresh good state.
  void expect_still_serving() {
    ASSERT_TRUE(wait_until([&] {
      writer_->write(good_state());
      auto r = observer_->ask("s1", {0.1});
      return r && r->status() == msg::REPLY_OK;
    }, 5s));
  }

  std::unique_ptr<Launcher> launch_;
  std::unique_ptr<Observer> observer_;
  std::unique_ptr<Process> prediction_;
  dds::ParticipantPtr foreign_;
  std::unique_ptr<dds::Topic<msg::GaitStatePubSubType>> topic_;
  std::unique_ptr<dds::Writer<msg::GaitStatePubSubType>> writer_;
  svc::LoadedModel model_;
  std::uint64_t seq_ = 0;
};

TEST_F(PredictionInputs, AGoodStateGivesEventsAndOkReplies) {
  start(193);
  writer_->write(good_state());
  ASSERT_TRUE(wait_until([&] { return !observer_->events("s1").empty(); }, 5s));
  const auto ev = observer_->events("s1").back();
  EXPECT_TRUE(ev.locked());
  for (const auto& leg : ev.legs())
    for (const auto& e : leg.events()) {
      EXPECT_TRUE(e.available());
      EXPECT_TRUE(std::isfinite(e.time_to_next_s()) && e.time_to_next_std_s() > 0.0);
    }
  auto r = observer_->ask("s1", {0.0, 0.2});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status(), msg::REPLY_OK);
  EXPECT_EQ(r->predictions().size(), 2u);
  EXPECT_NEAR(r->predictions()[0].angle_rad()[0], 0.1, 1e-12) << "horizon 0 returns the state's angle";
}

TEST_F(PredictionInputs, WrongSequenceSizesAreRejected) {
  start(194);
  msg::GaitState bad = good_state();
  bad.x_star().pop_back();
  bad.x_star_std().pop_back();
  writer_->write(bad);
  bad = good_state();
  bad.covariance().resize(bad.covariance().size() - 1);
  writer_->write(bad);
  ASSERT_TRUE(reason_reaches("wrong_size", 2)) << prediction_->log();
  // Events of one subject come in order from one writer: once the good state's event is here,
  // any event of the two bad ones would be too.
  const std::uint64_t bad_first = seq_ - 1, bad_last = seq_;
  const msg::GaitState after = good_state();
  writer_->write(after);
  ASSERT_TRUE(wait_until([&] { return events_with_seq(after.seq()) == 1; }, 5s));
  for (std::uint64_t q = bad_first; q <= bad_last; ++q) EXPECT_EQ(events_with_seq(q), 0u) << "an event from rejected state " << q;
  expect_still_serving();
}

TEST_F(PredictionInputs, NonFiniteStatesAreRejected) {
  start(195);
  msg::GaitState bad = good_state();
  bad.covariance()[3] = std::numeric_limits<double>::quiet_NaN();
  writer_->write(bad);
  bad = good_state();
  bad.v_hz(std::numeric_limits<double>::infinity());
  writer_->write(bad);
  ASSERT_TRUE(reason_reaches("non_finite", 2));
  expect_still_serving();
}

TEST_F(PredictionInputs, FiniteButImplausibleStatesAreRejected) {
  // Found by fuzz_msg_conversions: a 1e-300 Hz stride frequency or a 1e300 latent is finite, but
  // the predictor's time to event (phase / v) and stamps in ns would overflow; a sensed stride
  // without its spread made the event times NaN.
  start(205);
  msg::GaitState bad = good_state();
  bad.v_hz(1e-300);
  writer_->write(bad);
  bad = good_state();
  bad.x_star()[0] = 1e300;
  writer_->write(bad);
  bad = good_state();
  bad.covariance()[0] = 1e300;
  writer_->write(bad);
  bad = good_state();  // a sensed stride without its spread: the timer fusion (G11) would be NaN
  bad.sensed_stride_s()[0] = 1.1;
  bad.sensed_stride_std_s()[0] = std::numeric_limits<double>::quiet_NaN();
  writer_->write(bad);
  ASSERT_TRUE(reason_reaches("implausible", 4)) << prediction_->log();
  expect_still_serving();
}

TEST_F(PredictionInputs, AStateFromAnotherModelIsRejected) {
  start(196);
  msg::GaitState bad = good_state("s2");
  bad.model_id("sha256:0000000000000000000000000000dead");
  writer_->write(bad);
  ASSERT_TRUE(reason_reaches("model_mismatch", 1));
  auto r = observer_->ask("s2", {0.1});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status(), msg::REPLY_UNKNOWN_SUBJECT);
  expect_still_serving();
}

TEST_F(PredictionInputs, OversizedSequencesAreDroppedByTheReader) {
  start(197);
  msg::GaitState bad = good_state();
  bad.covariance().resize(msg::MAX_COVARIANCE + 1, 0.0);
  EXPECT_EQ(writer_->write(bad), dds::WriteStatus::kOutOfBounds) << "our own writer refuses it";
  EXPECT_TRUE(writer_->get().write(&bad)) << "a raw DataWriter sends it (fastddsgen 2.3 does not check bounds)";
  // A request with 65 horizons through a raw writer, too.
  dds::Topic<msg::HorizonRequestPubSubType> rq_topic(foreign_, dds::kHorizonRequestTopic);
  dds::Writer<msg::HorizonRequestPubSubType> rq_writer(rq_topic, dds::StreamKind::kRequest);
  ASSERT_TRUE(rq_writer.wait_for_readers(1, 10s));
  msg::HorizonRequest rq;
  rq.client_id("raw");
  rq.subject_id("s1");
  rq.signal_mask(1);
  rq.horizons_s(std::vector<double>(msg::MAX_HORIZONS + 1, 0.1));
  EXPECT_TRUE(rq_writer.get().write(&rq));
  ASSERT_TRUE(reason_reaches("out_of_bounds", 2));
  expect_still_serving();
}

TEST_F(PredictionInputs, DuplicateAndOlderStatesAreRejected) {
  start(198);
  const msg::GaitState first = good_state();
  const msg::GaitState second = good_state();
  writer_->write(first);
  writer_->write(second);
  writer_->write(second);  // duplicate
  writer_->write(first);   // older
  ASSERT_TRUE(reason_reaches("duplicate", 1));
  ASSERT_TRUE(reason_reaches("out_of_order", 1));
  // One event per accepted state; a third state's event, in order behind any from the rejected
  // two, closes the window.
  const msg::GaitState third = good_state();
  writer_->write(third);
  ASSERT_TRUE(wait_until([&] { return events_with_seq(third.seq()) == 1; }, 5s));
  EXPECT_EQ(events_with_seq(first.seq()), 1u);
  EXPECT_EQ(events_with_seq(second.seq()), 1u);
}

TEST_F(PredictionInputs, BadRequestsGetBadRequestRepliesAndAreCounted) {
  start(199);
  writer_->write(good_state());
  ASSERT_TRUE(wait_until([&] { return !observer_->events("s1").empty(); }, 5s));
  auto expect_bad = [&](const std::vector<double>& horizons, std::uint32_t mask) {
    auto r = observer_->ask("s1", horizons, mask);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status(), msg::REPLY_BAD_REQUEST) << r->detail();
    EXPECT_TRUE(r->predictions().empty());
  };
  expect_bad({-0.1}, 15);
  expect_bad({5.0}, 15);  // beyond max_horizon_s = 2
  expect_bad({std::numeric_limits<double>::quiet_NaN()}, 15);
  expect_bad({}, 15);
  expect_bad({0.1}, 0);
  expect_bad({0.1}, 16);
  auto r = observer_->ask("", {0.1});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status(), msg::REPLY_BAD_REQUEST);
  ASSERT_TRUE(reason_reaches("bad_request", 7));
  r = observer_->ask("nobody", {0.1});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status(), msg::REPLY_UNKNOWN_SUBJECT);
}

TEST_F(PredictionInputs, StaleAndNotUsableEstimatesAreNeverAnsweredAsFresh) {
  start(200, {"--max-age", "0.2"});
  writer_->write(good_state());
  ASSERT_TRUE(wait_until([&] { auto r = observer_->ask("s1", {0.1}); return r && r->status() == msg::REPLY_OK; }, 5s));
  // No new state: the estimate ages past --max-age and must then be answered as stale.
  std::optional<msg::HorizonReply> r;
  ASSERT_TRUE(wait_until([&] { r = observer_->ask("s1", {0.1}); return r && r->status() != msg::REPLY_OK; }, 5s));
  EXPECT_EQ(r->status(), msg::REPLY_ESTIMATE_STALE);
  EXPECT_TRUE(r->predictions().empty());
  EXPECT_GT(r->estimate_age_ns(), 200'000'000);
  // A fresh but initializing state: no estimate yet, and events marked unusable.
  msg::GaitState init = good_state();
  init.locked(false);
  init.mode(msg::ESTIMATOR_INITIALIZING);
  writer_->write(init);
  ASSERT_TRUE(wait_until([&] { auto r = observer_->ask("s1", {0.1}); return r && r->status() == msg::REPLY_NO_ESTIMATE_YET; }, 5s));
  ASSERT_TRUE(wait_until([&] { return !observer_->events("s1").back().locked(); }, 5s));
  const auto ev = observer_->events("s1").back();
  EXPECT_FALSE(ev.locked());
  EXPECT_FALSE(ev.legs()[0].events()[0].available());
}

}  // namespace
}  // namespace gaitcast::system_test

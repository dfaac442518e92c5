// Request/reply correlation: two clients x 200 requests each, concurrently, against one
// service that answers from its own worker thread. Every reply must reach the client that
// asked, for the request it asked (related_sample_identity + request_id), and nothing else.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include <gaitcastPubSubTypes.h>

#include "dds/request_reply.hpp"
#include "dds/topic_names.hpp"
#include "dds_test_support.hpp"
#include "runtime/bounded_queue.hpp"

namespace gaitcast::dds {
namespace {

using namespace std::chrono_literals;
using HorizonRequester = Requester<msg::HorizonRequestPubSubType, msg::HorizonReplyPubSubType>;
using HorizonReplier = Replier<msg::HorizonRequestPubSubType, msg::HorizonReplyPubSubType>;

constexpr std::uint32_t kDomain = 142;
constexpr int kRequestsPerClient = 200;

// The service: requests are queued by the DDS callback and answered by a worker thread,
// as the prediction service will do. Each prediction echoes a horizon it was asked for.
class EchoService {
 public:
  explicit EchoService(ParticipantPtr participant)
      : request_topic_(participant, kHorizonRequestTopic),
        reply_topic_(participant, kHorizonReplyTopic),
        replier_(request_topic_, reply_topic_,
                 [this](HorizonReplier::Incoming&& in) { queue_.push(std::move(in)); }),
        worker_([this] { serve(); }) {}

  ~EchoService() {
    queue_.close();
    worker_.join();
  }

  int failed_replies() const { return failed_.load(); }

 private:
  void serve() {
    for (;;) {
      auto in = queue_.pop_for(100ms);
      if (!in) {
        if (queue_.closed()) return;
        continue;
      }
      const msg::HorizonRequest& req = in->request;
      msg::HorizonReply reply;
      reply.client_id(req.client_id());
      reply.request_id(req.request_id());
      reply.subject_id(req.subject_id());
      reply.status(msg::REPLY_OK);
      reply.signal_mask(req.signal_mask());
      for (double h : req.horizons_s()) {
        msg::HorizonPrediction p;
        p.horizon_s(h);
        reply.predictions().push_back(p);
      }
      if (replier_.reply(reply, in->identity) != WriteStatus::kOk) ++failed_;
    }
  }

  Topic<msg::HorizonRequestPubSubType> request_topic_;
  Topic<msg::HorizonReplyPubSubType> reply_topic_;
  runtime::BoundedQueue<HorizonReplier::Incoming> queue_{256};
  HorizonReplier replier_;
  std::atomic<int> failed_{0};
  std::thread worker_;
};

struct ClientResult {
  int answered = 0;
  int content_mismatches = 0;
  RequesterCounters counters;
};

ClientResult run_client(const ParticipantPtr& participant, const std::string& client_id,
                        double horizon_offset) {
  Topic<msg::HorizonRequestPubSubType> request_topic(participant, kHorizonRequestTopic);
  Topic<msg::HorizonReplyPubSubType> reply_topic(participant, kHorizonReplyTopic);
  HorizonRequester requester(request_topic, reply_topic, client_id);
  ClientResult result;
  if (!requester.wait_for_service(10s)) return result;
  for (int i = 0; i < kRequestsPerClient; ++i) {
    msg::HorizonRequest req;
    req.subject_id("s1");
    req.signal_mask(msg::SIGNAL_ANGLE | msg::SIGNAL_JERK);
    // Horizons unique to this client and request, so a crossed reply is detected by content.
    req.horizons_s({horizon_offset + i * 1e-3, horizon_offset + i * 1e-3 + 0.5});
    const auto ticket = requester.send(req);  // sets req.client_id and req.request_id
    if (!ticket) continue;
    const auto reply = requester.wait(*ticket, 5s);
    if (!reply) continue;
    ++result.answered;
    const bool same = reply->client_id() == client_id && reply->request_id() == req.request_id() &&
                      reply->predictions().size() == 2 &&
                      reply->predictions()[0].horizon_s() == req.horizons_s()[0] &&
                      reply->predictions()[1].horizon_s() == req.horizons_s()[1];
    if (!same) ++result.content_mismatches;
  }
  result.counters = requester.counters();
  return result;
}

TEST(RequestReply, TwoClientsTwoHundredRequestsEachNoMismatch) {
  test::disable_intraprocess_delivery();
  auto service_participant = test::make_participant(kDomain, "rr-service");
  auto client_a = test::make_participant(kDomain, "rr-client-a");
  auto client_b = test::make_participant(kDomain, "rr-client-b");
  EchoService service(service_participant);

  ClientResult a, b;
  std::thread ta([&] { a = run_client(client_a, "client_a", 100.0); });
  std::thread tb([&] { b = run_client(client_b, "client_b", 200.0); });
  ta.join();
  tb.join();

  for (const ClientResult* r : {&a, &b}) {
    EXPECT_EQ(r->answered, kRequestsPerClient);
    EXPECT_EQ(r->content_mismatches, 0);
    EXPECT_EQ(r->counters.replies, static_cast<std::uint64_t>(kRequestsPerClient));
    EXPECT_EQ(r->counters.mismatched, 0u);
    EXPECT_EQ(r->counters.foreign, 0u) << "content filter let another client's reply through";
    EXPECT_EQ(r->counters.timeouts, 0u);
    EXPECT_EQ(r->counters.send_failed, 0u);
  }
  EXPECT_EQ(service.failed_replies(), 0);
}

TEST(RequestReply, RejectsClientIdsThatCannotBeFiltered) {
  EXPECT_THROW(check_client_id(""), DdsError);
  EXPECT_THROW(check_client_id("it's"), DdsError);
  EXPECT_THROW(check_client_id(std::string(33, 'c')), DdsError);
  EXPECT_NO_THROW(check_client_id("controller-1.left_hip"));
}

}  // namespace
}  // namespace gaitcast::dds

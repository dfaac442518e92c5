// gaitcast-controller-example: how an exoskeleton controller uses the prediction service.
//
//  1. Subscribe to gaitcast/gait_events for one subject (a content filter on subject_id, so
//     other subjects' events are not even sent to us). The callback only stores the newest
//     sample in a latest-value slot; the control loop reads it (never compute in callbacks).
//  2. Act only on events with locked = true (and treat bridging_gap = true as "predicted
//     through a sensor gap": usable with the larger std it carries).
//  3. Ask for horizons (request/reply, correlated by related_sample_identity) when the
//     controller needs a trajectory, e.g. the knee angle 100 ms ahead, and check the status:
//     ok / no estimate yet / estimate stale / unknown subject / bad request.
//
//   gaitcast-controller-example --subject synth01 --domain 0 --duration 10
// Exit code 0 when at least one locked event and one ok reply were received.
#include <chrono>
#include <cstdio>
#include <mutex>
#include <optional>
#include <thread>

#include <CLI/CLI.hpp>
#include <gaitcastPubSubTypes.h>

#include "common/clock.hpp"
#include "dds/reader.hpp"
#include "dds/request_reply.hpp"
#include "dds/topic_names.hpp"
#include "runtime/fastdds_log.hpp"
#include "runtime/stop_signal.hpp"

namespace gaitcast {
namespace {

/// The newest sample, handed from the DDS thread to the control loop.
template <class T>
class LatestValue {
 public:
  void put(T&& v) {
    std::lock_guard<std::mutex> lock(mutex_);
    value_ = std::move(v);
  }
  std::optional<T> take() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::optional<T> out = std::move(value_);
    value_.reset();
    return out;
  }

 private:
  std::mutex mutex_;
  std::optional<T> value_;
};

constexpr const char* kEventNames[] = {"IC", "FF", "HO", "TO"};

int run(int argc, char** argv) {
  CLI::App app{"Example controller client: gait events and horizon queries of one subject"};
  std::string subject = "synth01";
  int domain = 0;
  double duration_s = 10.0, horizon_s = 0.1, query_period_s = 1.0;
  app.add_option("--subject", subject, "Subject id")->capture_default_str();
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  app.add_option("--duration", duration_s, "Run this long, s")->capture_default_str();
  app.add_option("--horizon", horizon_s, "Horizon asked for, s")->capture_default_str();
  app.add_option("--query-period", query_period_s, "Seconds between horizon requests")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  dds::check_client_id(subject);  // also used in a filter expression below

  runtime::route_fastdds_log([](runtime::FastddsLogLevel, std::string_view cat, std::string_view text) {
    std::fprintf(stderr, "[fastdds %.*s] %.*s\n", static_cast<int>(cat.size()), cat.data(), static_cast<int>(text.size()),
                 text.data());
  });
  runtime::StopSignal stop;
  int locked_events = 0, ok_replies = 0, other_replies = 0;
  {
    dds::ParticipantConfig pc;  // no profile: loopback only; name one for a networked setup
    pc.domain_id = static_cast<std::uint32_t>(domain);
    pc.name = "gaitcast-controller-example";
    pc.loopback_transports = dds::LoopbackTransports::kUdp;
    auto participant = dds::Participant::create(pc);

    dds::Topic<msg::GaitEventsPubSubType> events_topic(participant, dds::kGaitEventsTopic);
    LatestValue<msg::GaitEvents> latest;
    dds::Reader<msg::GaitEventsPubSubType> events(
        events_topic.filtered(std::string(dds::kGaitEventsTopic) + "/" + subject, "subject_id = %0", {"'" + subject + "'"}),
        dds::StreamKind::kEstimate, [&](msg::GaitEvents&& e, const dds::fdds::SampleInfo&) { latest.put(std::move(e)); });

    dds::Topic<msg::HorizonRequestPubSubType> rq_topic(participant, dds::kHorizonRequestTopic);
    dds::Topic<msg::HorizonReplyPubSubType> rp_topic(participant, dds::kHorizonReplyTopic);
    dds::Requester<msg::HorizonRequestPubSubType, msg::HorizonReplyPubSubType> horizons(
        rq_topic, rp_topic, "controller-" + subject);
    if (!horizons.wait_for_service(std::chrono::seconds(10))) std::fprintf(stderr, "no prediction service yet\n");

    const std::int64_t end = svc::mono_ns() + static_cast<std::int64_t>(duration_s * 1e9);
    std::int64_t next_query = svc::mono_ns(), next_print = 0;
    while (!stop.stop_requested() && svc::mono_ns() < end) {
      // Control loop (here 100 Hz): use the newest events if any arrived.
      if (auto ev = latest.take()) {
        const std::int64_t now = svc::mono_ns();
        if (ev->locked() || ev->bridging_gap()) {
          ++locked_events;
          if (now >= next_print) {
            const auto& left = ev->legs()[0];
            const auto& right = ev->legs()[1];
            std::printf("events %s: left phase %.2f next %s in %.3f s, right phase %.2f next TO in %.3f s (+-%.3f)%s; "
                        "latency %.2f ms\n",
                        subject.c_str(), left.phase(), kEventNames[2], left.events()[2].time_to_next_s(), right.phase(),
                        right.events()[3].time_to_next_s(), right.events()[3].time_to_next_std_s(),
                        ev->bridging_gap() ? " [bridging a gap]" : "",
                        static_cast<double>(now - ev->joint_publish_mono_ns()) * 1e-6);
            next_print = now + 500'000'000;
          }
        }
      }
      if (svc::mono_ns() >= next_query) {
        msg::HorizonRequest rq;
        rq.subject_id(subject);
        rq.horizons_s({horizon_s});
        rq.signal_mask(msg::SIGNAL_ANGLE | msg::SIGNAL_VELOCITY);
        rq.request_mono_ns(svc::mono_ns());
        auto reply = horizons.call(rq, std::chrono::milliseconds(500));
        if (reply && reply->status() == msg::REPLY_OK) {
          ++ok_replies;
          const auto& p = reply->predictions()[0];
          std::printf("horizon %.3f s: knee_l %.3f rad (+-%.3f), knee_r %.3f rad (+-%.3f); round trip %.2f ms\n",
                      p.horizon_s(), p.angle_rad()[1], p.angle_std_rad()[1], p.angle_rad()[4], p.angle_std_rad()[4],
                      static_cast<double>(svc::mono_ns() - reply->request_mono_ns()) * 1e-6);
        } else {
          ++other_replies;
          std::printf("horizon: %s\n", reply ? reply->detail().c_str() : "no reply");
        }
        next_query = svc::mono_ns() + static_cast<std::int64_t>(query_period_s * 1e9);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  runtime::shutdown_fastdds_log();
  std::printf("locked events %d, ok replies %d, other replies %d\n", locked_events, ok_replies, other_replies);
  return locked_events > 0 && ok_replies > 0 ? 0 : 1;
}

}  // namespace
}  // namespace gaitcast

int main(int argc, char** argv) {
  try {
    return gaitcast::run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gaitcast-controller-example: %s\n", e.what());
    return 1;
  }
}

// gaitcast query: asks the prediction service for horizon predictions of one subject and
// prints them as a table (a DDS client; built only with GAITCAST_BUILD_DDS).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <thread>
#include <unistd.h>

#include <gaitcastPubSubTypes.h>

#include "commands.hpp"
#include "runtime/clock.hpp"
#include "dds/request_reply.hpp"
#include "dds/topic_names.hpp"
#include "vocabulary/gait_types.hpp"
#include "runtime/fastdds_log.hpp"

namespace gaitcast::cli {

namespace {

const char* status_name(msg::ReplyStatus s) {
  switch (s) {
    case msg::REPLY_OK: return "ok";
    case msg::REPLY_NO_ESTIMATE_YET: return "no estimate yet";
    case msg::REPLY_ESTIMATE_STALE: return "estimate stale";
    case msg::REPLY_UNKNOWN_SUBJECT: return "unknown subject";
    case msg::REPLY_BAD_REQUEST: return "bad request";
  }
  return "?";
}

std::uint32_t parse_signals(const std::string& text) {
  std::uint32_t mask = 0;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item == "angle") mask |= msg::SIGNAL_ANGLE;
    else if (item == "velocity") mask |= msg::SIGNAL_VELOCITY;
    else if (item == "acceleration") mask |= msg::SIGNAL_ACCELERATION;
    else if (item == "jerk") mask |= msg::SIGNAL_JERK;
    else throw std::invalid_argument("--signals: unknown signal '" + item + "' (angle, velocity, acceleration, jerk)");
  }
  return mask;
}

void print_reply(const msg::HorizonReply& r) {
  std::printf("subject %s: %s", r.subject_id().c_str(), status_name(r.status()));
  if (r.detail().size() > 0) std::printf(" (%s)", r.detail().c_str());
  std::printf("; state seq %llu, age %.1f ms%s%s\n", static_cast<unsigned long long>(r.state_seq()),
              static_cast<double>(r.estimate_age_ns()) * 1e-6, r.locked() ? ", locked" : "",
              r.bridging_gap() ? ", bridging a gap" : "");
  if (r.status() != msg::REPLY_OK) return;
  const std::uint32_t m = r.signal_mask();
  std::printf("%9s %-8s", "horizon_s", "joint");
  if (m & msg::SIGNAL_ANGLE) std::printf(" %20s", "angle rad (std)");
  if (m & msg::SIGNAL_VELOCITY) std::printf(" %20s", "velocity rad/s");
  if (m & msg::SIGNAL_ACCELERATION) std::printf(" %20s", "accel rad/s^2");
  if (m & msg::SIGNAL_JERK) std::printf(" %22s", "jerk rad/s^3");
  std::printf("\n");
  for (const auto& p : r.predictions()) {
    for (int c = 0; c < kChannels; ++c) {
      const auto i = static_cast<std::size_t>(c);
      std::printf("%9.3f %-8s", p.horizon_s(), channel_name(c));
      if (m & msg::SIGNAL_ANGLE) {
        if (r.angle_valid()[i]) std::printf(" %9.4f (%8.4f)", p.angle_rad()[i], p.angle_std_rad()[i]);
        else std::printf(" %20s", "n/a");
      }
      if (m & msg::SIGNAL_VELOCITY) std::printf(" %9.4f (%8.4f)", p.velocity_rad_s()[i], p.velocity_std_rad_s()[i]);
      if (m & msg::SIGNAL_ACCELERATION) std::printf(" %9.3f (%8.3f)", p.acceleration_rad_s2()[i], p.acceleration_std_rad_s2()[i]);
      if (m & msg::SIGNAL_JERK) std::printf(" %10.2f (%9.2f)", p.jerk_rad_s3()[i], p.jerk_std_rad_s3()[i]);
      std::printf("\n");
    }
  }
}

}  // namespace

Command add_query(CLI::App& app) {
  auto* sub = app.add_subcommand("query", "Ask the prediction service for horizon predictions (DDS client)");
  struct Opts {
    std::string subject;
    std::vector<double> horizons{0.05, 0.1, 0.5};
    std::string signals = "angle,velocity,acceleration,jerk";
    int domain = 0;
    std::string profiles_file, profile;
    std::string transports = "udp";
    std::string client_id;
    double timeout_s = 5.0;
    bool wait_ok = false;
  };
  auto o = std::make_shared<Opts>();
  sub->add_option("--subject", o->subject, "Subject id")->required();
  sub->add_option("--horizons", o->horizons, "Horizons, s (comma-separated)")->delimiter(',')->capture_default_str();
  sub->add_option("--signals", o->signals, "Signals: angle,velocity,acceleration,jerk")->capture_default_str();
  sub->add_option("--domain", o->domain, "DDS domain id")->envname("GAITCAST_DDS_DOMAIN")->check(CLI::Range(0, 232))->capture_default_str();
  sub->add_option("--profiles-file", o->profiles_file,
                  "Fast DDS XML profiles file (default: $FASTRTPS_DEFAULT_PROFILES_FILE)");
  sub->add_option("--profile", o->profile, "Participant profile (default: loopback-only QoS)")
      ->envname("GAITCAST_DDS_PROFILE");
  sub->add_option("--transports", o->transports, "Loopback transports: udp or udp+shm")
      ->check(CLI::IsMember({"udp", "udp+shm"}))->capture_default_str();
  sub->add_option("--client-id", o->client_id, "Client id (default query-<pid>)");
  sub->add_option("--timeout", o->timeout_s, "Seconds to wait for the service and the reply")->capture_default_str();
  sub->add_flag("--wait-ok", o->wait_ok, "Repeat the request until the reply is ok (or the timeout)");
  return [o]() {
    // Fast DDS logs to stdout by default; keep stdout for the table.
    runtime::route_fastdds_log([](runtime::FastddsLogLevel, std::string_view cat, std::string_view text) {
      std::fprintf(stderr, "[fastdds %.*s] %.*s\n", static_cast<int>(cat.size()), cat.data(),
                   static_cast<int>(text.size()), text.data());
    });
    int code = 1;
    {
      dds::ParticipantConfig pc;
      pc.domain_id = static_cast<std::uint32_t>(o->domain);
      pc.profiles_file = o->profiles_file;
      pc.profile = o->profile;
      pc.name = "gaitcast-query";
      pc.loopback_transports = o->transports == "udp+shm" ? dds::LoopbackTransports::kUdpAndShm : dds::LoopbackTransports::kUdp;
      pc.ownership = dds::ownership_from_environment();  // must match the services' dds.ownership
      auto participant = dds::Participant::create(pc);
      dds::Topic<msg::HorizonRequestPubSubType> rq_topic(participant, dds::kHorizonRequestTopic);
      dds::Topic<msg::HorizonReplyPubSubType> rp_topic(participant, dds::kHorizonReplyTopic);
      const std::string id = o->client_id.empty() ? "query-" + std::to_string(::getpid()) : o->client_id;
      dds::Requester<msg::HorizonRequestPubSubType, msg::HorizonReplyPubSubType> requester(rq_topic, rp_topic, id);
      const auto timeout = std::chrono::milliseconds(static_cast<long long>(o->timeout_s * 1e3));
      const auto deadline = std::chrono::steady_clock::now() + timeout;
      if (!requester.wait_for_service(timeout)) {
        std::fprintf(stderr, "gaitcast query: no prediction service on domain %d within %.1f s\n", o->domain, o->timeout_s);
      } else {
        msg::HorizonRequest rq;
        rq.subject_id(o->subject);
        rq.horizons_s(o->horizons);
        rq.signal_mask(parse_signals(o->signals));
        for (;;) {
          rq.request_mono_ns(runtime::mono_ns());
          const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
          auto reply = requester.call(rq, std::max(left, std::chrono::milliseconds(1)));
          if (!reply) {
            std::fprintf(stderr, "gaitcast query: no reply within %.1f s\n", o->timeout_s);
            break;
          }
          const bool ok = reply->status() == msg::REPLY_OK;
          if (ok || !o->wait_ok || std::chrono::steady_clock::now() >= deadline) {
            print_reply(*reply);
            code = ok ? 0 : 3;
            break;
          }
          std::this_thread::sleep_for(std::chrono::milliseconds(100));
        }
      }
    }
    runtime::shutdown_fastdds_log();
    return code;
  };
}

}  // namespace gaitcast::cli

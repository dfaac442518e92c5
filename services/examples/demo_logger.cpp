// gaitcast-demo-logger: the demo's recorder (deploy/demo, gaitcast demo-summary). It is what the
// example controller was before the client library (issue 14): it subscribes with the project's
// DDS layer directly, acts like a controller (locked events, horizon requests) and logs every
// sample it receives for the offline comparison with the truth. For a controller, start from
// gaitcast-controller-example (controller_example.cpp, on <gaitcast/client.hpp>) instead.
//
//   gaitcast-demo-logger --subject walker --log-dir out/ --log-joints --horizons 0.1,0.5
//
// DDS settings like the services: --domain (env GAITCAST_DDS_DOMAIN), --profile (env
// GAITCAST_DDS_PROFILE; none = loopback-only QoS), the profiles file from --profiles-file or
// $FASTRTPS_DEFAULT_PROFILES_FILE.
//
// Exit code: 0 when at least --expect-events locked events (default 1) and --expect-replies ok
// replies (default 1) arrived; with --expect-events the program ends as soon as they have
// (else after --duration). 1 otherwise, 2 on a usage or DDS error.
//
// --log-dir DIR writes what arrived, for offline comparison with the truth (gaitcast demo-summary):
//   events.csv  every GaitEvents sample (receipt time, stamps, locked, phases, 8 time-to-next)
//   states.csv  every GaitState sample (stamps, mode, solver, compute_ns, angles, sensed_events_used)
//   replies.csv one row per horizon of every reply (status, stamps, predicted angles and std)
//   joints.csv  with --log-joints: every JointState (seq, stamps, filter delay, angles); needs
//               read access to gaitcast/joint_state (not granted to controllers under `secure`)
#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <gaitcastPubSubTypes.h>

#include "runtime/clock.hpp"
#include "dds/reader.hpp"
#include "dds/request_reply.hpp"
#include "dds/topic_names.hpp"
#include "runtime/bounded_queue.hpp"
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
constexpr const char* kLegNames[] = {"L", "R"};

/// A sample and the instant it arrived (CLOCK_MONOTONIC, taken in the DDS callback).
template <class T>
struct Arrived {
  T sample;
  std::int64_t recv_mono_ns = 0;
};

/// One CSV log file.
class CsvFile {
 public:
  CsvFile() = default;
  CsvFile(const std::string& path, const std::string& header) : file_(std::fopen(path.c_str(), "w")) {
    if (file_ == nullptr) throw std::runtime_error("cannot write " + path);
    std::fprintf(file_, "%s\n", header.c_str());
  }
  ~CsvFile() {
    if (file_ != nullptr) std::fclose(file_);
  }
  CsvFile(const CsvFile&) = delete;
  CsvFile& operator=(const CsvFile&) = delete;
  std::FILE* get() const { return file_; }

 private:
  std::FILE* file_ = nullptr;
};

std::string joined(const char* prefix, int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s += std::string(i ? "," : "") + prefix + std::to_string(i);
  return s;
}

void log_event(std::FILE* f, const Arrived<msg::GaitEvents>& a) {
  const auto& e = a.sample;
  std::fprintf(f, "%lld,%llu,%lld,%llu,%llu,%lld,%lld,%d,%d", static_cast<long long>(a.recv_mono_ns),
               static_cast<unsigned long long>(e.seq()), static_cast<long long>(e.stamp_ns()),
               static_cast<unsigned long long>(e.state_seq()), static_cast<unsigned long long>(e.joint_seq()),
               static_cast<long long>(e.joint_publish_mono_ns()), static_cast<long long>(e.publish_mono_ns()),
               e.locked() ? 1 : 0, e.bridging_gap() ? 1 : 0);
  for (const auto& leg : e.legs()) std::fprintf(f, ",%.6f", leg.phase());
  for (const auto& leg : e.legs()) {
    for (const auto& ev : leg.events()) {
      if (ev.available()) std::fprintf(f, ",%.6f,%.6f", ev.time_to_next_s(), ev.time_to_next_std_s());
      else std::fprintf(f, ",,");
    }
  }
  std::fprintf(f, "\n");
}

void log_state(std::FILE* f, const Arrived<msg::GaitState>& a) {
  const auto& s = a.sample;
  std::fprintf(f, "%lld,%llu,%lld,%llu,%lld,%lld,%d,%d,%d,%u,%lld,%.6f,%.6f,%.6f",
               static_cast<long long>(a.recv_mono_ns), static_cast<unsigned long long>(s.seq()),
               static_cast<long long>(s.stamp_ns()), static_cast<unsigned long long>(s.joint_seq()),
               static_cast<long long>(s.joint_publish_mono_ns()), static_cast<long long>(s.publish_mono_ns()),
               static_cast<int>(s.mode()), s.locked() ? 1 : 0, static_cast<int>(s.solver_status()), s.iterations(),
               static_cast<long long>(s.compute_ns()), s.v_hz(), s.s_l(), s.s_r());
  for (int c = 0; c < 6; ++c) std::fprintf(f, ",%.6f", s.angle_rad()[static_cast<std::size_t>(c)]);
  std::fprintf(f, ",%llu\n", static_cast<unsigned long long>(s.sensed_events_used()));
}

void log_joint(std::FILE* f, const Arrived<msg::JointState>& a) {
  const auto& j = a.sample;
  std::fprintf(f, "%lld,%llu,%lld,%lld,%lld", static_cast<long long>(a.recv_mono_ns),
               static_cast<unsigned long long>(j.seq()), static_cast<long long>(j.stamp_ns()),
               static_cast<long long>(j.publish_mono_ns()), static_cast<long long>(j.source_delay_ns()));
  for (int c = 0; c < 6; ++c) std::fprintf(f, ",%.6f", j.angle_rad()[static_cast<std::size_t>(c)]);
  std::fprintf(f, "\n");
}

void log_reply(std::FILE* f, const msg::HorizonReply& r, std::int64_t recv_mono_ns) {
  for (const auto& p : r.predictions()) {
    std::fprintf(f, "%lld,%lld,%llu,%d,%llu,%lld,%lld,%d,%.6f,%lld", static_cast<long long>(r.request_mono_ns()),
                 static_cast<long long>(recv_mono_ns), static_cast<unsigned long long>(r.request_id()),
                 static_cast<int>(r.status()), static_cast<unsigned long long>(r.state_seq()),
                 static_cast<long long>(r.state_stamp_ns()), static_cast<long long>(r.estimate_age_ns()),
                 r.locked() ? 1 : 0, p.horizon_s(), static_cast<long long>(p.target_stamp_ns()));
    for (int c = 0; c < 6; ++c) {
      const auto i = static_cast<std::size_t>(c);
      if (r.angle_valid()[i]) std::fprintf(f, ",%.6f", p.angle_rad()[i]);
      else std::fprintf(f, ",");
    }
    for (int c = 0; c < 6; ++c) std::fprintf(f, ",%.6f", p.angle_std_rad()[static_cast<std::size_t>(c)]);
    for (int c = 0; c < 6; ++c) std::fprintf(f, ",%.6f", p.velocity_rad_s()[static_cast<std::size_t>(c)]);
    std::fprintf(f, "\n");
  }
}

int run(int argc, char** argv) {
  CLI::App app{"The demo's logger: gait events, states, replies (and joints) of one subject, as CSV"};
  std::string subject = "synth01", client_id, profiles_file, profile, transports = "udp", log_dir;
  int domain = 0, expect_events = 0, expect_replies = -1;
  double duration_s = 10.0, query_period_s = 1.0, print_period_s = 0.5, service_timeout_s = 10.0;
  std::vector<double> horizons{0.1};
  bool log_joints = false, quiet = false;
  app.add_option("--subject", subject, "Subject id")->capture_default_str();
  app.add_option("--domain", domain, "DDS domain id")
      ->envname("GAITCAST_DDS_DOMAIN")->check(CLI::Range(0, 232))->capture_default_str();
  app.add_option("--profiles-file", profiles_file, "Fast DDS XML profiles file (default: $FASTRTPS_DEFAULT_PROFILES_FILE)");
  app.add_option("--profile", profile, "Participant profile in it (default: loopback-only QoS)")
      ->envname("GAITCAST_DDS_PROFILE");
  app.add_option("--transports", transports, "Loopback transports without a profile: udp or udp+shm")
      ->check(CLI::IsMember({"udp", "udp+shm"}))->capture_default_str();
  app.add_option("--client-id", client_id, "Client id of the horizon requests (default controller-<subject>)");
  app.add_option("--duration", duration_s, "Run at most this long, s")->capture_default_str();
  app.add_option("--horizons,--horizon", horizons, "Horizons asked for, s (comma-separated)")
      ->delimiter(',')->capture_default_str();
  app.add_option("--query-period", query_period_s, "Seconds between horizon requests")->capture_default_str();
  app.add_option("--print-period", print_period_s, "Seconds between two printed event lines")->capture_default_str();
  app.add_option("--service-timeout", service_timeout_s, "Seconds to wait for the prediction service at start")
      ->capture_default_str();
  app.add_option("--expect-events", expect_events,
                 "Exit 0 as soon as this many locked events and --expect-replies ok replies arrived")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--expect-replies", expect_replies, "Ok horizon replies needed (default 1)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--log-dir", log_dir, "Write events.csv, states.csv, replies.csv (and joints.csv) here");
  app.add_flag("--log-joints", log_joints, "Also subscribe to joint_state and write joints.csv (needs --log-dir)");
  app.add_flag("--quiet", quiet, "Print only the final line");
  CLI11_PARSE(app, argc, argv);
  dds::check_client_id(subject);  // also used in a filter expression below
  if (client_id.empty()) client_id = "controller-" + subject;
  if (log_joints && log_dir.empty()) throw CLI::ValidationError("--log-joints", "needs --log-dir");
  const int need_events = expect_events > 0 ? expect_events : 1;
  const int need_replies = expect_replies >= 0 ? expect_replies : 1;
  const bool stop_when_met = expect_events > 0 || expect_replies >= 0;

  runtime::route_fastdds_log([](runtime::FastddsLogLevel, std::string_view cat, std::string_view text) {
    std::fprintf(stderr, "[fastdds %.*s] %.*s\n", static_cast<int>(cat.size()), cat.data(), static_cast<int>(text.size()),
                 text.data());
  });
  runtime::StopSignal stop;
  int locked_events = 0, ok_replies = 0, other_replies = 0;
  long long all_events = 0, states = 0, joints = 0;
  {
    // Log files (none without --log-dir).
    std::unique_ptr<CsvFile> events_csv, states_csv, replies_csv, joints_csv;
    if (!log_dir.empty()) {
      std::string legs;
      for (const char* leg : kLegNames) {
        for (const char* ev : kEventNames) legs += std::string(",") + leg + "_" + ev + "_t," + leg + "_" + ev + "_std";
      }
      events_csv = std::make_unique<CsvFile>(log_dir + "/events.csv",
                                             "recv_mono_ns,seq,stamp_ns,state_seq,joint_seq,joint_publish_mono_ns,"
                                             "publish_mono_ns,locked,bridging_gap,phase_l,phase_r" + legs);
      states_csv = std::make_unique<CsvFile>(log_dir + "/states.csv",
                                             "recv_mono_ns,seq,stamp_ns,joint_seq,joint_publish_mono_ns,publish_mono_ns,"
                                             "mode,locked,solver_status,iterations,compute_ns,v_hz,s_l,s_r," +
                                                 joined("angle", 6) + ",sensed_events_used");
      replies_csv = std::make_unique<CsvFile>(log_dir + "/replies.csv",
                                              "request_mono_ns,recv_mono_ns,request_id,status,state_seq,state_stamp_ns,"
                                              "estimate_age_ns,locked,horizon_s,target_stamp_ns," + joined("angle", 6) +
                                                  "," + joined("angle_std", 6) + "," + joined("velocity", 6));
      if (log_joints) {
        joints_csv = std::make_unique<CsvFile>(log_dir + "/joints.csv",
                                               "recv_mono_ns,seq,stamp_ns,publish_mono_ns,source_delay_ns," +
                                                   joined("angle", 6));
      }
    }
    const bool logging = events_csv != nullptr;

    dds::ParticipantConfig pc;  // no profile: loopback only; name one for a networked setup
    pc.domain_id = static_cast<std::uint32_t>(domain);
    pc.profiles_file = profiles_file;
    pc.profile = profile;
    pc.name = "gaitcast-demo-logger";
    pc.loopback_transports = transports == "udp+shm" ? dds::LoopbackTransports::kUdpAndShm : dds::LoopbackTransports::kUdp;
    pc.ownership = dds::ownership_from_environment();  // must match the services' dds.ownership
    auto participant = dds::Participant::create(pc);

    // What the control loop acts on: the newest events. What the log gets: every sample.
    LatestValue<msg::GaitEvents> latest;
    runtime::BoundedQueue<Arrived<msg::GaitEvents>> event_log(8192);
    runtime::BoundedQueue<Arrived<msg::GaitState>> state_log(8192);
    runtime::BoundedQueue<Arrived<msg::JointState>> joint_log(16384);
    dds::Topic<msg::GaitEventsPubSubType> events_topic(participant, dds::kGaitEventsTopic);
    dds::Reader<msg::GaitEventsPubSubType> events(
        events_topic.filtered(std::string(dds::kGaitEventsTopic) + "/" + subject, "subject_id = %0", {"'" + subject + "'"}),
        dds::StreamKind::kEstimate, [&](msg::GaitEvents&& e, const dds::fdds::SampleInfo&) {
          if (logging) event_log.push({e, runtime::mono_ns()});
          latest.put(std::move(e));
        });

    // Diagnostics for the log only (a controller needs neither): estimator steps, raw joints.
    std::optional<dds::Topic<msg::GaitStatePubSubType>> state_topic;
    std::optional<dds::Reader<msg::GaitStatePubSubType>> state_reader;
    std::optional<dds::Topic<msg::JointStatePubSubType>> joint_topic;
    std::optional<dds::Reader<msg::JointStatePubSubType>> joint_reader;
    if (logging) {
      state_topic.emplace(participant, dds::kGaitStateTopic);
      state_reader.emplace(
          state_topic->filtered(std::string(dds::kGaitStateTopic) + "/" + subject, "subject_id = %0", {"'" + subject + "'"}),
          dds::StreamKind::kEstimate,
          [&](msg::GaitState&& s, const dds::fdds::SampleInfo&) { state_log.push({std::move(s), runtime::mono_ns()}); });
    }
    if (log_joints) {
      joint_topic.emplace(participant, dds::kJointStateTopic);
      joint_reader.emplace(
          joint_topic->filtered(std::string(dds::kJointStateTopic) + "/" + subject, "subject_id = %0", {"'" + subject + "'"}),
          dds::StreamKind::kSensor,
          [&](msg::JointState&& j, const dds::fdds::SampleInfo&) { joint_log.push({std::move(j), runtime::mono_ns()}); });
    }
    auto drain_logs = [&] {
      while (auto a = event_log.try_pop()) {
        ++all_events;
        log_event(events_csv->get(), *a);
      }
      while (auto a = state_log.try_pop()) {
        ++states;
        log_state(states_csv->get(), *a);
      }
      while (auto a = joint_log.try_pop()) {
        ++joints;
        log_joint(joints_csv->get(), *a);
      }
    };

    dds::Topic<msg::HorizonRequestPubSubType> rq_topic(participant, dds::kHorizonRequestTopic);
    dds::Topic<msg::HorizonReplyPubSubType> rp_topic(participant, dds::kHorizonReplyTopic);
    dds::Requester<msg::HorizonRequestPubSubType, msg::HorizonReplyPubSubType> horizons_client(rq_topic, rp_topic,
                                                                                               client_id);
    if (!horizons_client.wait_for_service(std::chrono::milliseconds(static_cast<long long>(service_timeout_s * 1e3)))) {
      std::fprintf(stderr, "no prediction service yet\n");
    }
    if (!quiet) std::printf("controller: subject %s, client %s, domain %d, ready\n", subject.c_str(), client_id.c_str(), domain);
    std::fflush(stdout);

    const std::int64_t end = runtime::mono_ns() + static_cast<std::int64_t>(duration_s * 1e9);
    std::int64_t next_query = runtime::mono_ns(), next_print = 0, next_reply_print = 0;
    while (!stop.stop_requested() && runtime::mono_ns() < end) {
      // Control loop (here 100 Hz): use the newest events if any arrived.
      if (auto ev = latest.take()) {
        const std::int64_t now = runtime::mono_ns();
        if (ev->locked() || ev->bridging_gap()) {
          ++locked_events;
          if (!quiet && now >= next_print) {
            const auto& left = ev->legs()[0];
            const auto& right = ev->legs()[1];
            std::printf("events %s: left phase %.2f next %s in %.3f s, right phase %.2f next TO in %.3f s (+-%.3f)%s; "
                        "latency %.2f ms\n",
                        subject.c_str(), left.phase(), kEventNames[2], left.events()[2].time_to_next_s(), right.phase(),
                        right.events()[3].time_to_next_s(), right.events()[3].time_to_next_std_s(),
                        ev->bridging_gap() ? " [bridging a gap]" : "",
                        static_cast<double>(now - ev->joint_publish_mono_ns()) * 1e-6);
            next_print = now + static_cast<std::int64_t>(print_period_s * 1e9);
          }
        }
      }
      if (runtime::mono_ns() >= next_query) {
        msg::HorizonRequest rq;
        rq.subject_id(subject);
        rq.horizons_s(horizons);
        rq.signal_mask(msg::SIGNAL_ANGLE | msg::SIGNAL_VELOCITY);
        rq.request_mono_ns(runtime::mono_ns());
        next_query = rq.request_mono_ns() + static_cast<std::int64_t>(query_period_s * 1e9);
        auto reply = horizons_client.call(rq, std::chrono::milliseconds(500));
        const std::int64_t recv = runtime::mono_ns();
        if (reply && reply->status() == msg::REPLY_OK) {
          ++ok_replies;
          if (logging) log_reply(replies_csv->get(), *reply, recv);
          const auto& p = reply->predictions()[0];
          if (!quiet && recv >= next_reply_print) {
            next_reply_print = recv + static_cast<std::int64_t>(print_period_s * 1e9);
            std::printf("horizon %.3f s: knee_l %.3f rad (+-%.3f), knee_r %.3f rad (+-%.3f); round trip %.2f ms\n",
                        p.horizon_s(), p.angle_rad()[1], p.angle_std_rad()[1], p.angle_rad()[4], p.angle_std_rad()[4],
                        static_cast<double>(recv - reply->request_mono_ns()) * 1e-6);
          }
        } else {
          ++other_replies;
          if (!quiet && recv >= next_reply_print) {
            next_reply_print = recv + static_cast<std::int64_t>(print_period_s * 1e9);
            std::printf("horizon: %s\n", reply ? reply->detail().c_str() : "no reply");
          }
        }
      }
      if (logging) drain_logs();
      std::fflush(stdout);
      if (stop_when_met && locked_events >= need_events && ok_replies >= need_replies) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (logging) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      drain_logs();
    }
  }
  runtime::shutdown_fastdds_log();
  const bool met = locked_events >= need_events && ok_replies >= need_replies;
  std::printf("controller: locked events %d, ok replies %d, other replies %d", locked_events, ok_replies, other_replies);
  if (!log_dir.empty()) std::printf(", logged events %lld, states %lld, joints %lld", all_events, states, joints);
  std::printf(" -> %s (needed %d events, %d replies)\n", met ? "ok" : "NOT MET", need_events, need_replies);
  return met ? 0 : 1;
}

}  // namespace
}  // namespace gaitcast

int main(int argc, char** argv) {
  try {
    return gaitcast::run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gaitcast-demo-logger: %s\n", e.what());
    return 2;
  }
}

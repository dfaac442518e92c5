// gaitcast-link-probe: one side's view of the exoskeleton <-> lab PC link for
// tests/reliability/lossy_link.py (issue 13 item 4). Writes JSON lines to --out, flushed every
// 50 ms so the driver can read them while the run goes on; times are this host's
// CLOCK_MONOTONIC ns (one clock for both network namespaces of one machine):
//   {"k":"st", "r", "j", "p", "js", "l", "b"}  each GaitState received (--states; the exoskeleton
//       side: r receipt, j its JointState's publish_mono_ns, p the estimator's publish time,
//       js joint_seq, l locked, b bridging_gap)
//   {"k":"ev", same fields}                    each GaitEvents received (--events; the lab PC)
//   {"k":"ss", "r", "svc", "t", "pub", "rec", "miss", "ovr", "drop"}  each ServiceStatus (--statuses):
//       the service, its stamp_ns and counters (published, received, missing, overruns, dropped)
//   {"k":"poll", "t", "s", "j"}                every --poll-ms: the client library's judgement of
//       the newest events (G50: "ok", "stale", ...) and the joint_publish_mono_ns it holds
//   {"k":"hz", "t", "s", "age"}                every --horizon-ms: a horizon request's status
//       ("ok", "stale" for REPLY_ESTIMATE_STALE, ...) and the estimate age the service reported
// Runs until --duration has passed or SIGINT/SIGTERM.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <gaitcast/client.hpp>
#include <gaitcastPubSubTypes.h>
#include <nlohmann/json.hpp>

#include "runtime/clock.hpp"
#include "dds/reader.hpp"
#include "dds/topic_names.hpp"
#include "runtime/fastdds_log.hpp"

namespace gaitcast {
namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

// Lines collected by DDS and request threads, written by the main loop.
class LineSink {
 public:
  explicit LineSink(std::FILE* f) : file_(f) {}
  void add(nlohmann::json j) {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_.push_back(j.dump());
  }
  void flush() {
    std::vector<std::string> lines;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      lines.swap(pending_);
    }
    for (const auto& l : lines) std::fprintf(file_, "%s\n", l.c_str());
    std::fflush(file_);
  }

 private:
  std::FILE* file_;
  std::mutex mutex_;
  std::vector<std::string> pending_;
};

template <class Sample>
nlohmann::json step_line(const char* kind, const Sample& s) {
  return {{"k", kind},
          {"r", runtime::mono_ns()},
          {"j", s.joint_publish_mono_ns()},
          {"p", s.publish_mono_ns()},
          {"js", s.joint_seq()},
          {"l", s.locked()},
          {"b", s.bridging_gap()}};
}

const char* status_word(client::Status s) {
  switch (s) {
    case client::Status::kOk: return "ok";
    case client::Status::kNotLocked: return "not_locked";
    case client::Status::kNoEstimate: return "no_estimate";
    case client::Status::kStale: return "stale";
    case client::Status::kServiceAbsent: return "absent";
    case client::Status::kTimedOut: return "timeout";
    default: return client::to_string(s);
  }
}

int run(int argc, char** argv) {
  CLI::App app{"Logs one side's view of the exo <-> lab PC link (tests/reliability/lossy_link.py)"};
  int domain = 0;
  double duration = 60;
  int poll_ms = 10, horizon_ms = 50;
  bool states = false, events = false, statuses = false, use_client = false;
  std::string profile, subject = "exo01", out;
  app.add_option("--domain", domain)->required();
  app.add_option("--profile", profile, "Participant profile in $FASTRTPS_DEFAULT_PROFILES_FILE")->required();
  app.add_option("--subject", subject);
  app.add_option("--out", out, "JSON lines file")->required();
  app.add_option("--duration", duration, "Stop after this long, s");
  app.add_flag("--states", states, "Log every GaitState (the exoskeleton side)");
  app.add_flag("--events", events, "Log every GaitEvents");
  app.add_flag("--statuses", statuses, "Log every ServiceStatus (the services' counters)");
  app.add_flag("--client", use_client, "Poll the client library and send horizon requests (a controller)");
  app.add_option("--poll-ms", poll_ms)->check(CLI::Range(1, 1000));
  app.add_option("--horizon-ms", horizon_ms)->check(CLI::Range(10, 10000));
  CLI11_PARSE(app, argc, argv);
  runtime::route_fastdds_log([](runtime::FastddsLogLevel, std::string_view, std::string_view) {});
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  std::FILE* f = std::fopen(out.c_str(), "w");
  if (!f) {
    std::fprintf(stderr, "link-probe: cannot write %s\n", out.c_str());
    return 2;
  }
  LineSink sink(f);
  {
    dds::ParticipantConfig pc;
    pc.domain_id = static_cast<std::uint32_t>(domain);
    pc.profile = profile;
    pc.name = "gaitcast-link-probe";
    auto participant = dds::Participant::create(pc);
    dds::Topic<msg::GaitStatePubSubType> st(participant, dds::kGaitStateTopic);
    dds::Topic<msg::GaitEventsPubSubType> ev(participant, dds::kGaitEventsTopic);
    dds::Topic<msg::ServiceStatusPubSubType> ss(participant, dds::kServiceStatusTopic);
    std::unique_ptr<dds::Reader<msg::ServiceStatusPubSubType>> status_reader;
    if (statuses) {
      status_reader = std::make_unique<dds::Reader<msg::ServiceStatusPubSubType>>(
          ss, dds::StreamKind::kStatus, [&](msg::ServiceStatus&& s, const dds::fdds::SampleInfo&) {
            sink.add({{"k", "ss"}, {"r", runtime::mono_ns()}, {"svc", s.service().to_string()}, {"t", s.stamp_ns()},
                      {"pub", s.published()}, {"rec", s.received()}, {"miss", s.missing()}, {"ovr", s.overruns()},
                      {"drop", s.dropped()}});
          });
    }
    std::unique_ptr<dds::Reader<msg::GaitStatePubSubType>> state_reader;
    std::unique_ptr<dds::Reader<msg::GaitEventsPubSubType>> events_reader;
    if (states) {
      state_reader = std::make_unique<dds::Reader<msg::GaitStatePubSubType>>(
          st, dds::StreamKind::kEstimate, [&](msg::GaitState&& s, const dds::fdds::SampleInfo&) {
            if (s.subject_id().to_string() == subject) sink.add(step_line("st", s));
          });
    }
    if (events) {
      events_reader = std::make_unique<dds::Reader<msg::GaitEventsPubSubType>>(
          ev, dds::StreamKind::kEstimate, [&](msg::GaitEvents&& e, const dds::fdds::SampleInfo&) {
            if (e.subject_id().to_string() == subject) sink.add(step_line("ev", e));
          });
    }
    std::unique_ptr<client::Client> cl;
    if (use_client) {
      client::Options o;
      o.subject = subject;
      o.domain = domain;
      o.profile = profile;
      cl = std::make_unique<client::Client>(o);
    }
    const std::int64_t start = runtime::mono_ns();
    const std::int64_t end = start + static_cast<std::int64_t>(duration * 1e9);
    std::int64_t next_poll = start, next_horizon = start, next_flush = start;
    while (!g_stop && runtime::mono_ns() < end) {
      const std::int64_t now = runtime::mono_ns();
      if (cl && now >= next_poll) {
        const auto r = cl->latest_events();
        sink.add({{"k", "poll"}, {"t", now}, {"s", status_word(r.status)}, {"j", r.value.joint_publish_mono_ns}});
        next_poll += std::int64_t{poll_ms} * 1'000'000;
      }
      if (cl && now >= next_horizon) {
        cl->horizon_async({0.1}, [&sink](const client::Result<client::Horizon>& h) {
          sink.add({{"k", "hz"}, {"t", runtime::mono_ns()}, {"s", status_word(h.status)}, {"age", h.value.estimate_age_ns}});
        });
        next_horizon += std::int64_t{horizon_ms} * 1'000'000;
      }
      if (now >= next_flush) {
        sink.flush();
        next_flush += 50'000'000;
      }
      std::int64_t wake = next_flush;
      if (cl) wake = std::min({wake, next_poll, next_horizon});
      runtime::sleep_until_mono_ns(wake);
    }
    cl.reset();
  }
  sink.flush();
  std::fclose(f);
  runtime::shutdown_fastdds_log();
  return 0;
}

}  // namespace
}  // namespace gaitcast

int main(int argc, char** argv) {
  try {
    return gaitcast::run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "link-probe: %s\n", e.what());
    return 1;
  }
}

// gaitcast-soak-client: the client side of the soak (tests/reliability/soak.py; issue 7 item 4).
// On a loopback-only participant per client (the QoS built in code), for --warmup + --duration
// seconds:
//  - --clients requesters, each asking horizons at --rate Hz (subjects round robin), each on
//    its own participant and thread: replies OK / stale / other, timeouts (no reply within
//    --timeout-ms: a lost request or reply on the reliable request/reply topics), round-trip
//    p50/p99/max;
//  - a gait_state and a gait_events reader: per subject, the seq numbers received (both
//    topics are reliable: any gap is a lost sample), states later than one period after their
//    JointState (missed steps, the capacity criterion of tests/bench/service_probe.cpp),
//    JointStates without a state (joint_seq jumping), bridged / unlocked states;
//  - a host stall probe: one SCHED_FIFO 99 thread pinned to each CPU sleeps 1 ms in a loop and
//    records every wake-up more than --stall-ms late. Nothing in the guest can delay such a
//    thread (it outranks every process and does no work), so such a wake-up is the hypervisor
//    not running that vCPU. A late state is "explained by a host stall" when, without the
//    stalled time overlapping its JointState-to-GaitState interval, it would have been in time;
//    soak.py fails on unexplained late states only (docs/reliability.md "Soak");
// and prints one JSON object. Counting starts after --warmup (start-up searches).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <gaitcastPubSubTypes.h>
#include <nlohmann/json.hpp>

#include "runtime/clock.hpp"
#include "svc/status_publisher.hpp"
#include "dds/reader.hpp"
#include "dds/request_reply.hpp"
#include "dds/topic_names.hpp"
#include "runtime/fastdds_log.hpp"
#include "stall_probe.hpp"
#include "validation/statistics.hpp"

namespace gaitcast {
namespace {

using soak::Interval;
using soak::StallProbe;
using soak::merge;
using soak::stalled_within;
using Requester = dds::Requester<msg::HorizonRequestPubSubType, msg::HorizonReplyPubSubType>;

double percentile(const std::vector<std::int64_t>& v, double q) {
  return v.empty() ? 0.0 : validation::quantile(std::vector<double>(v.begin(), v.end()), q);
}

struct SeqTrack {
  std::uint64_t received = 0, lost = 0, duplicate_or_old = 0, last = 0;
  void add(std::uint64_t seq) {
    ++received;
    if (last != 0) {
      if (seq > last + 1) lost += seq - last - 1;
      if (seq <= last) ++duplicate_or_old;
    }
    last = std::max(last, seq);
  }
};

struct SubjectStats {
  SeqTrack states, events;
  std::uint64_t late = 0, never = 0, bridged = 0, unlocked = 0, last_joint_seq = 0;
  std::uint64_t reinitialized = 0, diverged = 0;
  std::int64_t last_joint_publish_ns = 0;
};

// A re-initialization seen while measuring: when (s from the start of the measured window),
// whom, and whether a divergence caused it (else a gap or repeated solver failures).
struct Reinit {
  double t_s = 0;
  std::string subject;
  bool diverged = false;
};

// JointStates that never got a state: the gap between two consecutive estimated ones.
struct Skip {
  Interval between;  // publication of the JointStates before and after the gap
  std::uint64_t steps = 0;
};

struct ClientStats {
  std::uint64_t sent = 0, ok = 0, stale = 0, other = 0, timeouts = 0, send_failed = 0, behind = 0;
  std::vector<std::int64_t> rtt;
};

dds::ParticipantPtr participant(int domain, const std::string& name, bool shm) {
  dds::ParticipantConfig pc;  // no profile: the loopback-only QoS built in code
  pc.domain_id = static_cast<std::uint32_t>(domain);
  pc.name = name;
  pc.loopback_transports = shm ? dds::LoopbackTransports::kUdpAndShm : dds::LoopbackTransports::kUdp;
  return dds::Participant::create(pc);
}

int run(int argc, char** argv) {
  CLI::App app{"Soak client: horizon queries at a fixed rate plus loss/miss accounting of gait_state/gait_events"};
  int domain = 0, clients = 10, subjects = 1, timeout_ms = 200, decimation = 1;
  double duration = 60, warmup = 5, rate = 100, period_ms = 10;
  std::string transports = "udp", prefix = "synth";
  app.add_option("--domain", domain)->required();
  app.add_option("--duration", duration, "Measured seconds (after the warm-up)");
  app.add_option("--warmup", warmup, "Seconds before counting starts");
  app.add_option("--clients", clients, "Horizon clients (one participant and thread each)")->check(CLI::Range(0, 64));
  app.add_option("--rate", rate, "Requests per second per client")->check(CLI::Range(1.0, 1000.0));
  app.add_option("--subjects", subjects, "Subjects <prefix>01.. to query, round robin")->check(CLI::Range(1, 999));
  app.add_option("--prefix", prefix);
  app.add_option("--timeout-ms", timeout_ms, "A reply later than this counts as a timeout");
  app.add_option("--period-ms", period_ms, "A state later than this after its JointState is a missed step");
  app.add_option("--decimation", decimation, "JointStates per estimator step (bridge rate / estimator rate)")
      ->check(CLI::Range(1, 100));
  app.add_option("--transports", transports)->check(CLI::IsMember({"udp", "udp+shm"}));
  double stall_ms = 2.0;
  bool monitor = true;
  app.add_flag("!--no-monitor", monitor,
               "Only the horizon clients: no gait_state/gait_events accounting and no stall probe (soak.py runs "
               "the monitor as a second instance at the services' priority, so the clients' load cannot starve it)");
  app.add_option("--stall-ms", stall_ms, "A probe wake-up later than this is a host stall")->check(CLI::Range(0.1, 100.0));
  CLI11_PARSE(app, argc, argv);
  runtime::route_fastdds_log([](runtime::FastddsLogLevel, std::string_view, std::string_view) {});
  const bool shm = transports == "udp+shm";
  const auto period_ns = static_cast<std::int64_t>(period_ms * 1e6);

  auto subject_name = [&](int i) {
    char b[48];
    std::snprintf(b, sizeof b, subjects >= 100 ? "%s%03d" : "%s%02d", prefix.c_str(), i + 1);
    return std::string(b);
  };

  std::mutex mutex;
  std::map<std::string, SubjectStats> per_subject;
  std::map<std::string, nlohmann::json> statuses;
  std::atomic<bool> measuring{false}, stop{false};
  std::vector<ClientStats> client_stats(static_cast<std::size_t>(clients));
  std::vector<Interval> late_intervals;
  std::vector<Skip> skips;
  std::vector<Reinit> reinits;
  constexpr std::size_t kMaxReinitsListed = 200;
  std::int64_t measure_start_ns = 0;  // written before `measuring` is set, read after
  StallProbe probe(static_cast<std::int64_t>(stall_ms * 1e6), monitor);
  {
    auto observer = participant(domain, monitor ? "gaitcast-soak-monitor" : "gaitcast-soak-load", shm);
    dds::Topic<msg::GaitStatePubSubType> st(observer, dds::kGaitStateTopic);
    dds::Topic<msg::GaitEventsPubSubType> ev(observer, dds::kGaitEventsTopic);
    dds::Topic<msg::ServiceStatusPubSubType> ss(observer, dds::kServiceStatusTopic);
    auto on_state = [&](msg::GaitState&& s, const dds::fdds::SampleInfo&) {
      std::lock_guard<std::mutex> lock(mutex);
      SubjectStats& sub = per_subject[s.subject_id().to_string()];
      if (!measuring) {  // keep the seq so the first measured one is compared with it
        sub.states.last = std::max(sub.states.last, s.seq());
        if (!s.bridging_gap() && s.joint_seq() > sub.last_joint_seq) {
          sub.last_joint_seq = s.joint_seq();
          sub.last_joint_publish_ns = s.joint_publish_mono_ns();
        }
        return;
      }
      sub.states.add(s.seq());
      if (s.bridging_gap()) {
        ++sub.bridged;
        return;
      }
      if (!s.locked()) ++sub.unlocked;
      if (s.reinitialized()) {
        ++sub.reinitialized;
        sub.diverged += s.diverged() ? 1 : 0;
        if (reinits.size() < kMaxReinitsListed)
          reinits.push_back({static_cast<double>(s.publish_mono_ns() - measure_start_ns) * 1e-9, s.subject_id().to_string(), s.diverged()});
      }
      if (s.publish_mono_ns() - s.joint_publish_mono_ns() > period_ns) {
        ++sub.late;
        late_intervals.push_back({s.joint_publish_mono_ns(), s.publish_mono_ns()});
      }
      const auto d = static_cast<std::uint64_t>(decimation);
      if (sub.last_joint_seq != 0 && s.joint_seq() > sub.last_joint_seq + d) {
        const std::uint64_t steps = (s.joint_seq() - sub.last_joint_seq) / d - 1;
        sub.never += steps;
        skips.push_back({{sub.last_joint_publish_ns, s.joint_publish_mono_ns()}, steps});
      }
      if (s.joint_seq() > sub.last_joint_seq) {
        sub.last_joint_seq = s.joint_seq();
        sub.last_joint_publish_ns = s.joint_publish_mono_ns();
      }
    };
    auto on_events = [&](msg::GaitEvents&& e, const dds::fdds::SampleInfo&) {
      std::lock_guard<std::mutex> lock(mutex);
      SubjectStats& sub = per_subject[e.subject_id().to_string()];
      if (!measuring) {
        sub.events.last = std::max(sub.events.last, e.seq());
        return;
      }
      sub.events.add(e.seq());
    };
    std::optional<dds::Reader<msg::GaitStatePubSubType>> states;
    std::optional<dds::Reader<msg::GaitEventsPubSubType>> events;
    if (monitor) {
      states.emplace(st, dds::StreamKind::kEstimate, on_state);
      events.emplace(ev, dds::StreamKind::kEstimate, on_events);
    }
    dds::Reader<msg::ServiceStatusPubSubType> status(ss, dds::StreamKind::kStatus, [&](msg::ServiceStatus&& s, const dds::fdds::SampleInfo&) {
      nlohmann::json j = svc::status_to_json(s);
      std::lock_guard<std::mutex> lock(mutex);
      statuses[s.service().to_string() + "/" + s.instance().to_string()] = j;
    });

    std::vector<std::thread> threads;
    for (int c = 0; c < clients; ++c) {
      threads.emplace_back([&, c] {
        ClientStats& cs = client_stats[static_cast<std::size_t>(c)];
        auto p = participant(domain, "gaitcast-soak-client-" + std::to_string(c), shm);
        dds::Topic<msg::HorizonRequestPubSubType> rq(p, dds::kHorizonRequestTopic);
        dds::Topic<msg::HorizonReplyPubSubType> rp(p, dds::kHorizonReplyTopic);
        Requester requester(rq, rp, "soak-" + std::to_string(c));
        requester.wait_for_service(std::chrono::seconds(10));
        msg::HorizonRequest request;
        request.horizons_s({0.05, 0.1, 0.2});
        request.signal_mask(15);
        const auto step = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / rate));
        auto next = std::chrono::steady_clock::now();
        int k = c;  // clients start on different subjects
        while (!stop) {
          request.subject_id(subject_name(k++ % subjects));
          request.request_mono_ns(runtime::mono_ns());
          const bool counted = measuring;
          const auto ticket = requester.send(request);
          std::optional<msg::HorizonReply> reply;
          if (ticket) reply = requester.wait(*ticket, std::chrono::milliseconds(timeout_ms));
          if (counted) {
            ++cs.sent;
            if (!ticket) {
              ++cs.send_failed;
            } else if (!reply) {
              ++cs.timeouts;
            } else {
              cs.rtt.push_back(runtime::mono_ns() - reply->request_mono_ns());
              if (reply->status() == msg::REPLY_OK) {
                ++cs.ok;
              } else if (reply->status() == msg::REPLY_ESTIMATE_STALE) {
                ++cs.stale;
              } else {
                ++cs.other;
              }
            }
          }
          next += step;
          const auto now = std::chrono::steady_clock::now();
          if (next < now) {  // this client fell behind its rate (slow replies): do not burst
            if (counted) ++cs.behind;
            next = now;
          }
          std::this_thread::sleep_until(next);
        }
      });
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(warmup));
    measure_start_ns = runtime::mono_ns();
    measuring = true;
    std::this_thread::sleep_for(std::chrono::duration<double>(duration));
    measuring = false;
    stop = true;
    for (auto& t : threads) t.join();
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  probe.stop();
  runtime::shutdown_fastdds_log();

  std::lock_guard<std::mutex> lock(mutex);
  nlohmann::json out;
  std::uint64_t late = 0, never = 0, st_rx = 0, st_lost = 0, ev_rx = 0, ev_lost = 0, bridged = 0, unlocked = 0, old = 0;
  std::uint64_t reinitialized = 0, diverged = 0;
  for (const auto& [id, s] : per_subject) {
    reinitialized += s.reinitialized;
    diverged += s.diverged;
    late += s.late;
    never += s.never;
    st_rx += s.states.received;
    st_lost += s.states.lost;
    ev_rx += s.events.received;
    ev_lost += s.events.lost;
    old += s.states.duplicate_or_old + s.events.duplicate_or_old;
    bridged += s.bridged;
    unlocked += s.unlocked;
  }
  out["subjects_seen"] = per_subject.size();
  out["states_received"] = st_rx;
  out["states_lost"] = st_lost;
  out["events_received"] = ev_rx;
  out["events_lost"] = ev_lost;
  out["duplicate_or_old"] = old;
  out["late_steps"] = late;
  out["never_estimated"] = never;
  out["missed_steps"] = late + never;
  // Late states the host's stalls account for: on time once the stalled time is taken out.
  const auto stalls = merge(probe.stalls());
  std::uint64_t explained = 0;
  const bool probe_valid = probe.realtime_threads() == probe.cpus();
  for (const auto& iv : late_intervals) {
    if (!probe_valid) break;
    if (iv.end - iv.begin - stalled_within(iv, stalls) <= period_ns) ++explained;
  }
  // Skipped JointStates the host's stalls account for: the bridge (or estimator) lost at least
  // that many periods to stalls between the estimated samples either side.
  std::uint64_t never_explained = 0;
  for (const auto& sk : skips) {
    if (!probe_valid) break;
    const std::int64_t stalled = stalled_within(sk.between, stalls);
    if (stalled >= static_cast<std::int64_t>(sk.steps) * period_ns) never_explained += sk.steps;
  }
  std::int64_t worst_late = 0;
  for (const auto& iv : late_intervals) worst_late = std::max(worst_late, iv.end - iv.begin);
  out["late_worst_ms"] = static_cast<double>(worst_late) * 1e-6;
  out["late_explained_by_host_stalls"] = explained;
  out["late_unexplained"] = late - explained;
  out["never_explained_by_host_stalls"] = never_explained;
  out["never_unexplained"] = never - never_explained;
  out["stall_probe_realtime_threads"] = probe.realtime_threads();
  out["stall_probe_cpus"] = probe.cpus();
  out["host_stalls"] = stalls.size();
  out["host_stall_worst_ms"] = static_cast<double>(probe.worst_ns()) * 1e-6;
  out["stall_threshold_ms"] = stall_ms;
  out["bridged_states"] = bridged;
  out["unlocked_states"] = unlocked;
  out["reinitializations"] = reinitialized;
  out["reinitializations_after_divergence"] = diverged;
  nlohmann::json listed = nlohmann::json::array();
  for (const Reinit& r : reinits) listed.push_back({{"t_s", r.t_s}, {"subject", r.subject}, {"diverged", r.diverged}});
  out["reinitializations_listed"] = listed;  // the first kMaxReinitsListed
  std::uint64_t sent = 0, ok = 0, stale = 0, other = 0, timeouts = 0, failed = 0, behind = 0;
  std::vector<std::int64_t> rtt;
  for (const auto& c : client_stats) {
    sent += c.sent;
    ok += c.ok;
    stale += c.stale;
    other += c.other;
    timeouts += c.timeouts;
    failed += c.send_failed;
    behind += c.behind;
    rtt.insert(rtt.end(), c.rtt.begin(), c.rtt.end());
  }
  out["clients"] = clients;
  out["requests_sent"] = sent;
  out["replies_ok"] = ok;
  out["replies_stale"] = stale;
  out["replies_other"] = other;
  out["request_timeouts"] = timeouts;
  out["send_failed"] = failed;
  out["client_behind_rate"] = behind;
  out["request_rate_hz"] = duration > 0 ? static_cast<double>(sent) / duration : 0.0;
  out["rtt_p50_us"] = static_cast<double>(percentile(rtt, 0.5)) * 1e-3;
  out["rtt_p99_us"] = static_cast<double>(percentile(rtt, 0.99)) * 1e-3;
  out["rtt_max_us"] = rtt.empty() ? 0.0 : static_cast<double>(*std::max_element(rtt.begin(), rtt.end())) * 1e-3;
  out["status"] = statuses;
  std::printf("%s\n", out.dump(1).c_str());
  return 0;
}

}  // namespace
}  // namespace gaitcast

int main(int argc, char** argv) { return gaitcast::run(argc, argv); }

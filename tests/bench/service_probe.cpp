// gaitcast-service-probe: listens to the services' topics on loopback for a while and reports,
// as one JSON object on stdout:
//  - end-to-end latency of gait_events (receipt here minus the originating JointState's
//    publish_mono_ns; same host, so one CLOCK_MONOTONIC), p50/p99/max, bridged ones excluded;
//  - missed steps per the capacity criterion: a gait_state published later than one estimator
//    period after its JointState, or a JointState with no gait_state at all (joint_seq jumps
//    by more than the decimation factor);
//  - per-subject counts and rates, the worst age of the newest estimate a controller holds
//    (GaitEvents arrival minus the JointState publication of the previous fresh one), the
//    JointStates offered (joint_seq span of each subject's states / decimation);
//  - the first and last ServiceStatus of every service instance inside the window.
// Used by tests/bench/service_bench.py and by hand:
//   gaitcast-service-probe --domain 7 --duration 10 --warmup 3 --decimation 1 --period-ms 10
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <gaitcastPubSubTypes.h>
#include <nlohmann/json.hpp>

#include "runtime/clock.hpp"
#include "svc/status_publisher.hpp"
#include "dds/reader.hpp"
#include "dds/topic_names.hpp"
#include "runtime/fastdds_log.hpp"
#include "validation/statistics.hpp"

namespace gaitcast {
namespace {

struct SubjectStats {
  std::uint64_t states = 0, bridged = 0, unlocked = 0, events = 0, late = 0, missing = 0;
  std::uint64_t last_joint_seq = 0, first_joint_seq = 0;
  std::int64_t last_event_joint_ns = 0;  // joint_publish_mono_ns of the newest fresh GaitEvents
  std::int64_t max_age_ns = 0;           // worst age of the newest estimate held (issue 13)
};

double percentile(const std::vector<std::int64_t>& v, double q) {
  return v.empty() ? 0.0 : validation::quantile(std::vector<double>(v.begin(), v.end()), q);
}

int run(int argc, char** argv) {
  CLI::App app{"Measures end-to-end latency and missed steps of the running gaitcast services"};
  int domain = 0;
  double duration = 10, warmup = 2, period_ms = 10;
  int decimation = 1, expected = 0;
  bool no_states = false;
  std::string transports = "udp";
  app.add_option("--domain", domain)->required();
  app.add_option("--duration", duration, "Measuring time, s (after the warm-up)");
  app.add_option("--warmup", warmup, "Ignore this long first, s (start-up searches)");
  app.add_option("--period-ms", period_ms, "Estimator period: a state later than this after its JointState is a missed step");
  app.add_option("--decimation", decimation, "JointStates per estimator step (bridge rate / estimator rate)");
  app.add_flag("--no-states", no_states,
               "Judge steps by the GaitEvents (published by the prediction service) and read no GaitState: "
               "at thousands of states per second this probe's own reader fell behind (issue 13)");
  std::string prefix, start_file;
  app.add_option("--start-file", start_file, "Start measuring when this file exists (--warmup is then the latest start)");
  app.add_option("--prefix", prefix, "Count only subjects whose id starts with this (others are load)");
  app.add_option("--subjects", expected, "Subjects expected: fewer seen makes min_subject_rate_hz 0");
  app.add_option("--transports", transports)->check(CLI::IsMember({"udp", "udp+shm"}));
  CLI11_PARSE(app, argc, argv);
  runtime::route_fastdds_log([](runtime::FastddsLogLevel, std::string_view, std::string_view) {});

  std::mutex mutex;
  std::map<std::string, SubjectStats> subjects;
  std::vector<std::int64_t> e2e, state_latency;
  std::map<std::string, nlohmann::json> statuses, first_statuses, series;
  const std::int64_t probe_start_ns = runtime::mono_ns();
  std::atomic<bool> measuring{false};
  const auto period_ns = static_cast<std::int64_t>(period_ms * 1e6);
  {
    dds::ParticipantConfig pc;
    pc.domain_id = static_cast<std::uint32_t>(domain);
    pc.name = "gaitcast-service-probe";
    pc.loopback_transports = transports == "udp" ? dds::LoopbackTransports::kUdp : dds::LoopbackTransports::kUdpAndShm;
    auto participant = dds::Participant::create(pc);
    dds::Topic<msg::GaitStatePubSubType> st(participant, dds::kGaitStateTopic);
    dds::Topic<msg::GaitEventsPubSubType> ev(participant, dds::kGaitEventsTopic);
    dds::Topic<msg::ServiceStatusPubSubType> ss(participant, dds::kServiceStatusTopic);
    // One estimate (GaitState, or with --no-states the GaitEvents made from it) against the
    // capacity criterion; `publish_ns` is when it was written, by the estimator or prediction.
    auto count_step = [&](SubjectStats& sub, bool bridged, bool locked, std::uint64_t joint_seq, std::int64_t publish_ns,
                          std::int64_t joint_publish_ns) {
      ++sub.states;
      if (bridged) {
        ++sub.bridged;
        return;
      }
      if (!locked) ++sub.unlocked;
      const std::int64_t lat = publish_ns - joint_publish_ns;
      state_latency.push_back(lat);
      if (lat > period_ns) ++sub.late;
      if (sub.last_joint_seq != 0 && joint_seq > sub.last_joint_seq + static_cast<std::uint64_t>(decimation)) {
        sub.missing += (joint_seq - sub.last_joint_seq) / static_cast<std::uint64_t>(decimation) - 1;
      }
      if (sub.first_joint_seq == 0) sub.first_joint_seq = joint_seq;
      sub.last_joint_seq = std::max(sub.last_joint_seq, joint_seq);
    };
    std::unique_ptr<dds::Reader<msg::GaitStatePubSubType>> state_reader;
    if (!no_states) {
      state_reader = std::make_unique<dds::Reader<msg::GaitStatePubSubType>>(
          st, dds::StreamKind::kEstimate, [&](msg::GaitState&& s, const dds::fdds::SampleInfo&) {
            if (!measuring || s.subject_id().to_string().rfind(prefix, 0) != 0) return;
            std::lock_guard<std::mutex> lock(mutex);
            count_step(subjects[s.subject_id().to_string()], s.bridging_gap(), s.locked(), s.joint_seq(),
                       s.publish_mono_ns(), s.joint_publish_mono_ns());
          });
    }
    dds::Reader<msg::GaitEventsPubSubType> events_reader(ev, dds::StreamKind::kEstimate, [&](msg::GaitEvents&& e, const dds::fdds::SampleInfo&) {
      const std::int64_t now = runtime::mono_ns();
      if (!measuring || e.subject_id().to_string().rfind(prefix, 0) != 0) return;
      std::lock_guard<std::mutex> lock(mutex);
      SubjectStats& sub = subjects[e.subject_id().to_string()];
      if (no_states) count_step(sub, e.bridging_gap(), e.locked(), e.joint_seq(), e.publish_mono_ns(), e.joint_publish_mono_ns());
      if (e.bridging_gap()) return;
      ++sub.events;
      e2e.push_back(now - e.joint_publish_mono_ns());
      // Just before this arrival the controller held the previous estimate: its age then.
      if (sub.last_event_joint_ns != 0) sub.max_age_ns = std::max(sub.max_age_ns, now - sub.last_event_joint_ns);
      sub.last_event_joint_ns = std::max(sub.last_event_joint_ns, e.joint_publish_mono_ns());
    });
    dds::Reader<msg::ServiceStatusPubSubType> status_reader(ss, dds::StreamKind::kStatus, [&](msg::ServiceStatus&& s, const dds::fdds::SampleInfo&) {
      nlohmann::json j = svc::status_to_json(s);
      j["stamp_ns"] = s.stamp_ns();
      const std::string key = s.service().to_string() + "/" + s.instance().to_string();
      std::lock_guard<std::mutex> lock(mutex);
      series[key].push_back({{"t_s", static_cast<double>(s.stamp_ns() - probe_start_ns) * 1e-9}, {"health", j["health"]},
                             {"subjects", j["subjects"]}, {"dropped", j["dropped"]}, {"published", j["published"]},
                             {"measuring", measuring.load()}});
      if (!measuring) return;
      if (!first_statuses.count(key)) first_statuses[key] = j;
      statuses[key] = j;
    });
    if (start_file.empty()) {
      std::this_thread::sleep_for(std::chrono::duration<double>(warmup));
    } else {
      // Started by the caller (e.g. 2 s after a load drop), at the latest after --warmup.
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(warmup);
      while (std::chrono::steady_clock::now() < deadline && !std::filesystem::exists(start_file)) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    }
    measuring = true;
    std::this_thread::sleep_for(std::chrono::duration<double>(duration));
    {
      // A subject's estimate ages until the window's end too.
      std::lock_guard<std::mutex> lock(mutex);
      const std::int64_t end = runtime::mono_ns();
      for (auto& [id, sub] : subjects) {
        if (sub.last_event_joint_ns != 0) sub.max_age_ns = std::max(sub.max_age_ns, end - sub.last_event_joint_ns);
      }
      measuring = false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  runtime::shutdown_fastdds_log();

  std::lock_guard<std::mutex> lock(mutex);
  nlohmann::json out;
  std::uint64_t late = 0, missing = 0, states = 0, events = 0, bridged = 0, unlocked = 0, offered = 0;
  double min_rate = expected > 0 && subjects.size() < static_cast<std::size_t>(expected) ? 0.0 : 1e300;
  std::int64_t max_age = 0;
  for (const auto& [id, s] : subjects) {
    const double rate = static_cast<double>(s.states - s.bridged) / duration;
    min_rate = std::min(min_rate, rate);
    max_age = std::max(max_age, s.max_age_ns);
    if (s.first_joint_seq != 0) offered += (s.last_joint_seq - s.first_joint_seq) / static_cast<std::uint64_t>(decimation) + 1;
    late += s.late;
    missing += s.missing;
    states += s.states;
    events += s.events;
    bridged += s.bridged;
    unlocked += s.unlocked;
    out["per_subject"][id] = {{"states", s.states}, {"events", s.events}, {"late", s.late}, {"missing", s.missing},
                              {"bridged", s.bridged}, {"unlocked", s.unlocked}, {"rate_hz", rate},
                              {"max_age_ms", static_cast<double>(s.max_age_ns) * 1e-6}};
  }
  out["subjects"] = subjects.size();
  out["offered_steps"] = offered;
  out["min_subject_rate_hz"] = subjects.empty() ? 0.0 : min_rate;
  out["max_estimate_age_ms"] = static_cast<double>(max_age) * 1e-6;
  out["first_status"] = first_statuses;
  out["status_series"] = series;  // every status received, t_s from the probe's start
  out["states"] = states;
  out["events"] = events;
  out["bridged"] = bridged;
  out["unlocked"] = unlocked;
  out["missed_steps"] = late + missing;
  out["late_steps"] = late;
  out["missing_steps"] = missing;
  out["e2e_p50_us"] = static_cast<double>(percentile(e2e, 0.5)) * 1e-3;
  out["e2e_p99_us"] = static_cast<double>(percentile(e2e, 0.99)) * 1e-3;
  out["e2e_max_us"] = e2e.empty() ? 0.0 : static_cast<double>(*std::max_element(e2e.begin(), e2e.end())) * 1e-3;
  out["state_p50_us"] = static_cast<double>(percentile(state_latency, 0.5)) * 1e-3;
  out["state_p99_us"] = static_cast<double>(percentile(state_latency, 0.99)) * 1e-3;
  out["status"] = statuses;
  std::printf("%s\n", out.dump(1).c_str());
  return 0;
}

}  // namespace
}  // namespace gaitcast

int main(int argc, char** argv) { return gaitcast::run(argc, argv); }

// gaitcast-controller-example: how an exoskeleton controller uses gaitcast, on the client
// library <gaitcast/client.hpp> (no DDS in sight; the same in C: controller_example.c, and in
// Python: controller_example.py).
//
//  - a 100 Hz control loop polls the newest gait events and acts only on Status::kOk (locked,
//    or bridging a sensor gap with the larger std it then carries);
//  - every --query-period it asks for the joint angles --horizons ahead (blocking, at most the
//    request timeout) and prints the knees with their std.
//
//   gaitcast-controller-example --subject synth01 --duration 10
//   gaitcast-controller-example --subject exo01 --expect-events 50 --expect-replies 3 --duration 30
//
// DDS: --domain (env GAITCAST_DDS_DOMAIN), --profile (env GAITCAST_DDS_PROFILE; none = loopback
// only), --profiles-file (default $FASTRTPS_DEFAULT_PROFILES_FILE). Exit code 0 when at least
// --expect-events ok events (default 1) and --expect-replies ok replies (default 1) arrived
// (with either option given it ends as soon as they have, else after --duration); 1 otherwise,
// 2 on a usage or set-up error. The demo's logging controller is gaitcast-demo-logger.
#include <chrono>
#include <cstdio>
#include <thread>

#include <CLI/CLI.hpp>
#include <gaitcast/client.hpp>

#include "runtime/stop_signal.hpp"

namespace gc = gaitcast::client;
using namespace std::chrono;

int run(int argc, char** argv) {
  CLI::App app{"Example controller: gait events and horizon queries of one subject (client library)"};
  gc::Options o = gc::Options::from_environment("synth01");
  std::vector<double> horizons{0.1};
  int expect_events = 0, expect_replies = -1;
  double duration_s = 10, query_period_s = 1, print_period_s = 0.5, service_timeout_s = 10;
  bool quiet = false;
  app.add_option("--subject", o.subject, "Subject id")->capture_default_str();
  app.add_option("--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  app.add_option("--profiles-file", o.profiles_file, "Fast DDS XML profiles file");
  app.add_option("--profile", o.profile, "Participant profile in it (default: loopback-only QoS)");
  app.add_option("--client-id", o.client_id, "Client id of the horizon requests (default: unique)");
  app.add_option("--duration", duration_s, "Run at most this long, s")->capture_default_str();
  app.add_option("--horizons,--horizon", horizons, "Horizons asked for, s")->delimiter(',')->capture_default_str();
  app.add_option("--query-period", query_period_s, "Seconds between horizon requests")->capture_default_str();
  app.add_option("--print-period", print_period_s, "Seconds between printed lines")->capture_default_str();
  app.add_option("--service-timeout", service_timeout_s, "Seconds to wait for the service at start")->capture_default_str();
  app.add_option("--expect-events", expect_events, "Ok events needed; exit as soon as met")->check(CLI::NonNegativeNumber);
  app.add_option("--expect-replies", expect_replies, "Ok replies needed (default 1)")->check(CLI::NonNegativeNumber);
  app.add_flag("--quiet", quiet, "Print only the final line");
  CLI11_PARSE(app, argc, argv);
  const int need_events = expect_events > 0 ? expect_events : 1, need_replies = expect_replies >= 0 ? expect_replies : 1;
  const bool stop_when_met = expect_events > 0 || expect_replies >= 0;

  gaitcast::runtime::StopSignal stop;
  int ok_events = 0, ok_replies = 0, other_replies = 0;
  {
    gc::Client client(o);
    if (!client.wait_for_service(milliseconds(static_cast<long long>(service_timeout_s * 1e3)))) {
      std::fprintf(stderr, "no prediction service yet\n");
    }
    if (!quiet) std::printf("controller: subject %s, client %s, domain %d, ready\n", o.subject.c_str(),
                            client.client_id().c_str(), o.domain);
    std::fflush(stdout);
    const auto end = steady_clock::now() + duration<double>(duration_s);
    auto next_query = steady_clock::now(), next_print = next_query, next_reply_print = next_query;
    std::uint64_t last_seq = 0;
    while (!stop.stop_requested() && steady_clock::now() < end) {
      const auto now = steady_clock::now();
      const gc::Result<gc::Events> ev = client.latest_events();  // the control loop's input
      if (ev.ok() && ev.value.seq != last_seq) {
        last_seq = ev.value.seq;
        ++ok_events;
        if (!quiet && now >= next_print) {
          const auto& left = ev.value.legs[gc::kLeft];
          const auto& right = ev.value.legs[gc::kRight];
          std::printf("events %s: left phase %.2f next HO in %.3f s, right phase %.2f next TO in %.3f s (+-%.3f)%s\n",
                      o.subject.c_str(), left.phase, left.events[gc::kHO].time_to_next_s, right.phase,
                      right.events[gc::kTO].time_to_next_s, right.events[gc::kTO].time_to_next_std_s,
                      ev.value.bridging_gap ? " [bridging a gap]" : "");
          next_print = now + duration_cast<steady_clock::duration>(duration<double>(print_period_s));
        }
      }
      if (now >= next_query) {
        next_query = now + duration_cast<steady_clock::duration>(duration<double>(query_period_s));
        const gc::Result<gc::Horizon> h = client.horizon(horizons);
        const bool print = !quiet && steady_clock::now() >= next_reply_print;
        if (print) next_reply_print = steady_clock::now() + duration_cast<steady_clock::duration>(duration<double>(print_period_s));
        if (h.ok() && !h.value.points.empty()) {
          ++ok_replies;
          const gc::HorizonPoint& p = h.value.points[0];
          if (print) std::printf("horizon %.3f s: knee_l %.3f rad (+-%.3f), knee_r %.3f rad (+-%.3f); round trip %.2f ms\n",
                                 p.horizon_s, p.angle_rad[gc::kKneeL], p.angle_std_rad[gc::kKneeL], p.angle_rad[gc::kKneeR],
                                 p.angle_std_rad[gc::kKneeR], h.value.round_trip_ns * 1e-6);
        } else {
          ++other_replies;
          if (print) std::printf("horizon: %s %s\n", gc::to_string(h.status), h.detail.c_str());
        }
      }
      std::fflush(stdout);
      if (stop_when_met && ok_events >= need_events && ok_replies >= need_replies) break;
      std::this_thread::sleep_for(milliseconds(10));
    }
  }
  const bool met = ok_events >= need_events && ok_replies >= need_replies;
  std::printf("controller: locked events %d, ok replies %d, other replies %d -> %s (needed %d events, %d replies)\n",
              ok_events, ok_replies, other_replies, met ? "ok" : "NOT MET", need_events, need_replies);
  return met ? 0 : 1;
}

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gaitcast-controller-example: %s\n", e.what());
    return 2;
  }
}

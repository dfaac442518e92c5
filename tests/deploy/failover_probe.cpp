// gaitcast-failover-probe: reads gait_state and gait_events like a controller of a fail-over
// deployment (EXCLUSIVE ownership, docs/method.md G32) and prints one line per sample,
//   <topic> <subject> <receipt CLOCK_MONOTONIC ns> <joint_seq> <left phase, cycles> <writer>
// where <writer> tells the writing instances apart (a hash of its GUID). failover_test.py
// reads the lines to measure the gap after kill -9 of the primary and the takeover's jump.
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <mutex>
#include <thread>

#include <CLI/CLI.hpp>
#include <gaitcastPubSubTypes.h>

#include "dds/reader.hpp"
#include "dds/topic_names.hpp"
#include "runtime/stop_signal.hpp"

namespace gaitcast {
namespace {

std::int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

std::size_t writer_id(const dds::fdds::SampleInfo& info) {
  std::size_t h = 0;
  const auto* bytes = reinterpret_cast<const unsigned char*>(&info.publication_handle);
  for (std::size_t i = 0; i < sizeof(info.publication_handle); ++i) h = h * 131 + bytes[i];
  return h % 1'000'000;
}

std::mutex print_mutex;

void print(const char* topic, const char* subject, std::uint64_t joint_seq, double phase,
           const dds::fdds::SampleInfo& info) {
  std::lock_guard<std::mutex> lock(print_mutex);
  std::printf("%s %s %" PRId64 " %" PRIu64 " %.5f %zu\n", topic, subject, mono_ns(), joint_seq, phase,
              writer_id(info));
  std::fflush(stdout);
}

int run(int argc, char** argv) {
  CLI::App app{"Prints every gait_state / gait_events sample read with EXCLUSIVE ownership"};
  int domain = 0;
  if (const char* d = std::getenv("GAITCAST_DDS_DOMAIN")) domain = std::atoi(d);
  double duration_s = 30.0;
  std::string profile;
  app.add_option("--domain", domain, "DDS domain id (default $GAITCAST_DDS_DOMAIN, else 0)")->check(CLI::Range(0, 232));
  app.add_option("--profile", profile, "participant profile in $FASTRTPS_DEFAULT_PROFILES_FILE");
  app.add_option("--duration", duration_s, "seconds to read, then exit 0")->check(CLI::Range(0.1, 600.0));
  CLI11_PARSE(app, argc, argv);

  runtime::StopSignal stop;
  try {
    dds::ParticipantConfig config;
    config.domain_id = static_cast<std::uint32_t>(domain);
    config.profile = profile;
    config.name = "gaitcast-failover-probe";
    config.loopback_transports = dds::LoopbackTransports::kUdp;
    config.ownership = dds::Ownership::kExclusive;
    auto participant = dds::Participant::create(config);
    dds::Topic<msg::GaitStatePubSubType> states(participant, dds::kGaitStateTopic);
    dds::Topic<msg::GaitEventsPubSubType> events(participant, dds::kGaitEventsTopic);
    dds::Reader<msg::GaitStatePubSubType> state_reader(
        states, dds::StreamKind::kEstimate, [](msg::GaitState&& s, const dds::fdds::SampleInfo& info) {
          print("state", s.subject_id().c_str(), s.joint_seq(), s.s_l() - std::floor(s.s_l()), info);
        });
    dds::Reader<msg::GaitEventsPubSubType> events_reader(
        events, dds::StreamKind::kEstimate, [](msg::GaitEvents&& e, const dds::fdds::SampleInfo& info) {
          print("events", e.subject_id().c_str(), e.joint_seq(), e.legs()[0].phase(), info);
        });
    const std::int64_t end = mono_ns() + static_cast<std::int64_t>(duration_s * 1e9);
    while (!stop.stop_requested() && mono_ns() < end) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const dds::ReaderCounters sc = state_reader.counters(), ec = events_reader.counters();
    std::fprintf(stderr, "failover-probe: states %" PRIu64 " from %d writer(s), events %" PRIu64 " from %d writer(s)\n",
                 sc.received, state_reader.matched_writers(), ec.received, events_reader.matched_writers());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "failover-probe: %s\n", e.what());
    return 2;
  }
  return 0;
}

}  // namespace
}  // namespace gaitcast

int main(int argc, char** argv) { return gaitcast::run(argc, argv); }

// gaitcast-dds-probe: stand-in publisher / subscriber of the project's real IDL types, built on
// the project's own DDS helpers (common/dds: loopback QoS unless a profile is named, type
// information not announced, project QoS per stream kind). Deployment tests use it where the
// real services will later run (tests/deploy/README.md), so it takes the same DDS settings:
// domain, profiles file ($FASTRTPS_DEFAULT_PROFILES_FILE) and participant profile.
//
//   gaitcast-dds-probe pub --topic gait_events --count 50 --rate 50 [--profile P] [--domain D]
//   gaitcast-dds-probe sub --topic gait_events --expect 40 --timeout 20
//   gaitcast-dds-probe sub --topic gait_events --expect-none --timeout 5
//
// Exit codes: 0 expectation met; 1 not met (nothing matched, too few samples, or samples where
// none were expected); 2 usage or participant creation failed; 3 the writer/reader itself was
// refused (e.g. by DDS Security access control). Last line: "probe: key=value ...".
#include <atomic>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastrtps/config.h>
#include <gaitcastPubSubTypes.h>

#include "dds/participant.hpp"
#include "dds/reader.hpp"
#include "dds/topic_names.hpp"
#include "dds/writer.hpp"
#include "runtime/stop_signal.hpp"
#include "standin_samples.hpp"

namespace gaitcast {
namespace {

namespace fdds = dds::fdds;
using namespace std::chrono_literals;

struct Options {
  std::string mode;
  std::uint32_t domain = 0;
  std::string profiles_file;
  std::string profile;
  std::string name = "gaitcast-dds-probe";
  std::string topic = "gait_events";
  std::string subject = "probe01";
  int count = 50;
  double rate_hz = 50.0;
  int wait_readers = 1;
  double match_timeout_s = 20.0;
  double linger_s = 1.0;
  int drop_every = 0;
  int invalid_every = 0;
  long long t0_ns = -1;
  int expect = 1;
  bool expect_none = false;
  double timeout_s = 20.0;
  bool print = false;
};

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

/// Counts remote participants seen by discovery (and, with security, those that failed
/// authentication). Fast DDS calls it from its discovery thread.
class DiscoveryCounter : public fdds::DomainParticipantListener {
 public:
  void on_participant_discovery(fdds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
    if (info.status == Status::DISCOVERED_PARTICIPANT) {
      std::lock_guard<std::mutex> lock(mutex_);
      seen_.insert(info.info.m_guid.guidPrefix);
    }
  }
#if HAVE_SECURITY
  void onParticipantAuthentication(
      fdds::DomainParticipant*,
      eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::AUTHENTICATION_STATUS;
    if (info.status == Status::UNAUTHORIZED_PARTICIPANT) ++unauthorized_;
  }
#endif
  std::size_t discovered() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return seen_.size();
  }
  int unauthorized() const { return unauthorized_.load(); }

 private:
  mutable std::mutex mutex_;
  std::set<eprosima::fastrtps::rtps::GuidPrefix_t> seen_;
  std::atomic<int> unauthorized_{0};
};

template <class P>
struct TopicTraits;
template <>
struct TopicTraits<msg::JointStatePubSubType> {
  static constexpr const char* name = dds::kJointStateTopic;
  static constexpr dds::StreamKind kind = dds::StreamKind::kSensor;
  static msg::JointState make(const Options& o, std::uint64_t seq, std::int64_t t0) {
    auto s = standin::joint_state(o.subject, seq, o.rate_hz, t0);
    if (o.invalid_every > 0 && seq % static_cast<std::uint64_t>(o.invalid_every) == 0) {
      s.angle_valid()[1] = false;  // a knee encoder fault
    }
    return s;
  }
};
template <>
struct TopicTraits<msg::GaitStatePubSubType> {
  static constexpr const char* name = dds::kGaitStateTopic;
  static constexpr dds::StreamKind kind = dds::StreamKind::kEstimate;
  static msg::GaitState make(const Options& o, std::uint64_t seq, std::int64_t t0) {
    return standin::gait_state(o.subject, seq, o.rate_hz, t0);
  }
};
template <>
struct TopicTraits<msg::GaitEventsPubSubType> {
  static constexpr const char* name = dds::kGaitEventsTopic;
  static constexpr dds::StreamKind kind = dds::StreamKind::kEstimate;
  static msg::GaitEvents make(const Options& o, std::uint64_t seq, std::int64_t t0) {
    return standin::gait_events(o.subject, seq, o.rate_hz, t0);
  }
};

void report(const char* what, const DiscoveryCounter& discovery, long long a, long long b,
            const char* a_name, const char* b_name) {
  std::printf("probe: %s %s=%lld %s=%lld participants_discovered=%zu unauthorized=%d\n", what,
              a_name, a, b_name, b, discovery.discovered(), discovery.unauthorized());
  std::fflush(stdout);
}

template <class P>
int run_pub(const dds::ParticipantPtr& participant, const Options& o,
            const DiscoveryCounter& discovery, runtime::StopSignal& stop) {
  dds::Topic<P> topic(participant, TopicTraits<P>::name);
  std::unique_ptr<dds::Writer<P>> writer;
  try {
    writer = std::make_unique<dds::Writer<P>>(topic, TopicTraits<P>::kind);
  } catch (const dds::DdsError& e) {
    std::fprintf(stderr, "probe: writer refused: %s\n", e.what());
    report("pub-refused", discovery, 0, 0, "published", "matched");
    return 3;
  }
  const auto match_timeout = std::chrono::milliseconds(static_cast<long long>(o.match_timeout_s * 1e3));
  if (o.wait_readers > 0 && !writer->wait_for_readers(o.wait_readers, match_timeout)) {
    std::fprintf(stderr, "probe: only %d of %d readers matched within %.1f s\n",
                 writer->matched_readers(), o.wait_readers, o.match_timeout_s);
    report("pub-unmatched", discovery, 0, writer->matched_readers(), "published", "matched");
    return 1;
  }
  // The reader side learns about this writer a little after we learn about it (discovery is
  // asymmetric): give it a moment so the first best-effort samples are not dropped.
  if (o.wait_readers > 0) std::this_thread::sleep_for(300ms);
  const std::int64_t t0 = o.t0_ns >= 0 ? o.t0_ns : monotonic_ns();
  const auto period = std::chrono::nanoseconds(static_cast<long long>(1e9 / o.rate_hz));
  auto next = std::chrono::steady_clock::now();
  long long published = 0;
  for (int i = 1; i <= o.count && !stop.stop_requested(); ++i) {
    const auto seq = static_cast<std::uint64_t>(i);
    if (!(o.drop_every > 0 && seq % static_cast<std::uint64_t>(o.drop_every) == 0)) {
      if (writer->write(TopicTraits<P>::make(o, seq, t0)) == dds::WriteStatus::kOk) ++published;
    }
    next += period;
    std::this_thread::sleep_until(next);
  }
  stop.wait_for(std::chrono::milliseconds(static_cast<long long>(o.linger_s * 1e3)));
  report("pub", discovery, published, writer->matched_readers(), "published", "matched");
  return 0;
}

template <class P>
int run_sub(const dds::ParticipantPtr& participant, const Options& o,
            const DiscoveryCounter& discovery, runtime::StopSignal& stop) {
  dds::Topic<P> topic(participant, TopicTraits<P>::name);
  std::atomic<long long> received{0};
  std::atomic<long long> foreign{0};
  std::unique_ptr<dds::Reader<P>> reader;
  try {
    reader = std::make_unique<dds::Reader<P>>(
        topic, TopicTraits<P>::kind,
        [&](typename P::type&& s, const fdds::SampleInfo&) {
          if (!o.subject.empty() && s.subject_id() != o.subject) {
            ++foreign;
            return;
          }
          const long long n = ++received;
          if (o.print) {
            std::printf("%s subject=%s seq=%llu stamp_ns=%lld\n", TopicTraits<P>::name,
                        s.subject_id().c_str(), static_cast<unsigned long long>(s.seq()),
                        static_cast<long long>(s.stamp_ns()));
          }
          if (!o.expect_none && n >= o.expect) stop.request_stop();
        });
  } catch (const dds::DdsError& e) {
    std::fprintf(stderr, "probe: reader refused: %s\n", e.what());
    report("sub-refused", discovery, 0, 0, "received", "matched");
    return 3;
  }
  stop.wait_for(std::chrono::milliseconds(static_cast<long long>(o.timeout_s * 1e3)));
  const long long n = received.load();
  const int matched = reader->counters().matched_writers;
  report("sub", discovery, n, matched, "received", "matched");
  if (o.expect_none) return n == 0 && matched == 0 ? 0 : 1;
  return n >= o.expect ? 0 : 1;
}

template <class P>
int run(const dds::ParticipantPtr& participant, const Options& o,
        const DiscoveryCounter& discovery, runtime::StopSignal& stop) {
  return o.mode == "pub" ? run_pub<P>(participant, o, discovery, stop)
                         : run_sub<P>(participant, o, discovery, stop);
}

int probe_main(int argc, char** argv) {
  Options o;
  CLI::App app{"Stand-in Fast DDS publisher/subscriber of gaitcast's IDL types (tests)"};
  app.require_subcommand(1, 1);
  for (const char* mode : {"pub", "sub"}) {
    auto* sub = app.add_subcommand(mode, std::string(mode) == "pub" ? "publish stand-in samples"
                                                                    : "count received samples");
    sub->add_option("--domain", o.domain, "DDS domain id")->envname("GAITCAST_DDS_DOMAIN");
    sub->add_option("--profiles-file", o.profiles_file,
                    "Fast DDS XML file (default $FASTRTPS_DEFAULT_PROFILES_FILE)");
    sub->add_option("--profile", o.profile, "participant profile (default: loopback QoS in code)")
        ->envname("GAITCAST_DDS_PROFILE");
    sub->add_option("--name", o.name, "participant name");
    sub->add_option("--topic", o.topic, "joint_state, gait_state or gait_events")
        ->check(CLI::IsMember({"joint_state", "gait_state", "gait_events"}));
    sub->add_option("--subject", o.subject, "subject id (sub: only count this one; '' = any)");
    sub->add_option("--rate", o.rate_hz, "sample rate, Hz (pub: sending rate and stamps)")
        ->check(CLI::Range(1.0, 5000.0));
    if (std::string(mode) == "pub") {
      sub->add_option("--count", o.count, "samples to publish")->check(CLI::Range(0, 10000000));
      sub->add_option("--wait-readers", o.wait_readers, "readers to wait for before publishing");
      sub->add_option("--match-timeout", o.match_timeout_s, "s to wait for them");
      sub->add_option("--linger", o.linger_s, "s to stay after the last sample (reliable repair)");
      sub->add_option("--drop-every", o.drop_every, "skip every k-th sequence number (gaps)");
      sub->add_option("--invalid-every", o.invalid_every,
                      "joint_state: mark knee_l invalid on every k-th sample");
      sub->add_option("--t0-ns", o.t0_ns, "stamp of sample 1 (default: CLOCK_MONOTONIC now)");
    } else {
      sub->add_option("--expect", o.expect, "succeed once this many samples arrived");
      sub->add_flag("--expect-none", o.expect_none,
                    "listen for --timeout; succeed only if nothing matched or arrived");
      sub->add_option("--timeout", o.timeout_s, "s to wait");
      sub->add_flag("--print", o.print, "print every sample");
    }
  }
  CLI11_PARSE(app, argc, argv);
  o.mode = app.get_subcommands().front()->get_name();

  runtime::StopSignal stop;
  DiscoveryCounter discovery;
  dds::ParticipantPtr participant;
  try {
    dds::ParticipantConfig config;
    config.domain_id = o.domain;
    config.profiles_file = o.profiles_file;
    config.profile = o.profile;
    config.name = o.name;
    config.loopback_transports = dds::LoopbackTransports::kUdp;
    participant = dds::Participant::create(config);
  } catch (const dds::DdsError& e) {
    std::fprintf(stderr, "probe: %s\n", e.what());
    std::printf("probe: participant-failed\n");
    return 2;
  }
  // Set after creation (Participant takes no listener): discoveries in the first moment may
  // be missed, so tests assert on matched endpoints and samples, not on this count alone.
  participant->get().set_listener(&discovery, fdds::StatusMask::none());
  int rc = 2;
  if (o.topic == "joint_state") rc = run<msg::JointStatePubSubType>(participant, o, discovery, stop);
  if (o.topic == "gait_state") rc = run<msg::GaitStatePubSubType>(participant, o, discovery, stop);
  if (o.topic == "gait_events") rc = run<msg::GaitEventsPubSubType>(participant, o, discovery, stop);
  participant->get().set_listener(nullptr);
  return rc;
}

}  // namespace
}  // namespace gaitcast

int main(int argc, char** argv) {
  const int rc = gaitcast::probe_main(argc, argv);
  eprosima::fastdds::dds::Log::Flush();
  return rc;
}

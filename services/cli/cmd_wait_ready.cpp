// gaitcast wait-ready: waits until the named services report themselves up on
// gaitcast/service_status (health ok or degraded), so scripts need not grep logs (a DDS client;
// built only with GAITCAST_BUILD_DDS).
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include <gaitcastPubSubTypes.h>

#include "commands.hpp"
#include "dds/reader.hpp"
#include "dds/topic_names.hpp"
#include "runtime/fastdds_log.hpp"
#include "svc/status_publisher.hpp"

namespace gaitcast::cli {

namespace {

/// Up: running its loop, healthy or not (degraded still serves). Starting, failed and
/// stopping are not up.
bool is_up(msg::HealthState h) { return h == msg::HEALTH_OK || h == msg::HEALTH_DEGRADED; }

std::set<std::string> parse_services(const std::string& text) {
  static const std::set<std::string> known{"encoder-bridge", "estimator", "prediction"};
  std::set<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!known.count(item)) {
      throw std::invalid_argument("--service: unknown service '" + item + "' (encoder-bridge, estimator, prediction)");
    }
    out.insert(item);
  }
  if (out.empty()) throw std::invalid_argument("--service: give at least one service");
  return out;
}

struct Seen {
  msg::HealthState health = msg::HEALTH_STARTING;
  std::string instance, detail;
};

}  // namespace

Command add_wait_ready(CLI::App& app) {
  auto* sub = app.add_subcommand("wait-ready", "Wait until services report themselves up on gaitcast/service_status");
  struct Opts {
    std::string services;
    double timeout_s = 15.0;
    int domain = 0;
    std::string profiles_file, profile;
    std::string transports = "udp";
  };
  auto o = std::make_shared<Opts>();
  sub->add_option("--service", o->services, "Services, comma-separated: encoder-bridge, estimator, prediction")->required();
  sub->add_option("--timeout", o->timeout_s, "Seconds to wait; exit 1 after it")->check(CLI::Range(0.0, 3600.0))->capture_default_str();
  sub->add_option("--domain", o->domain, "DDS domain id")->envname("GAITCAST_DDS_DOMAIN")->check(CLI::Range(0, 232))->capture_default_str();
  sub->add_option("--profiles-file", o->profiles_file, "Fast DDS XML profiles file (default: $FASTRTPS_DEFAULT_PROFILES_FILE)");
  sub->add_option("--profile", o->profile, "Participant profile (default: loopback-only QoS)")->envname("GAITCAST_DDS_PROFILE");
  sub->add_option("--transports", o->transports, "Loopback transports: udp or udp+shm")
      ->check(CLI::IsMember({"udp", "udp+shm"}))->capture_default_str();
  return [o]() {
    std::set<std::string> wanted;
    try {
      wanted = parse_services(o->services);
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "gaitcast wait-ready: %s\n", e.what());
      return 2;
    }
    runtime::route_fastdds_log([](runtime::FastddsLogLevel, std::string_view cat, std::string_view text) {
      std::fprintf(stderr, "[fastdds %.*s] %.*s\n", static_cast<int>(cat.size()), cat.data(),
                   static_cast<int>(text.size()), text.data());
    });
    std::mutex mutex;
    std::condition_variable changed;
    std::map<std::string, Seen> seen;  // per service: its latest status (the up instance, if any)
    auto all_up = [&] {
      for (const auto& s : wanted) {
        const auto it = seen.find(s);
        if (it == seen.end() || !is_up(it->second.health)) return false;
      }
      return true;
    };
    bool ok = false;
    {
      dds::ParticipantConfig pc;
      pc.domain_id = static_cast<std::uint32_t>(o->domain);
      pc.profiles_file = o->profiles_file;
      pc.profile = o->profile;
      pc.name = "gaitcast-wait-ready";
      pc.loopback_transports = o->transports == "udp+shm" ? dds::LoopbackTransports::kUdpAndShm : dds::LoopbackTransports::kUdp;
      auto participant = dds::Participant::create(pc);
      dds::Topic<msg::ServiceStatusPubSubType> topic(participant, dds::kServiceStatusTopic);
      dds::Reader<msg::ServiceStatusPubSubType> reader(topic, dds::StreamKind::kStatus, [&](msg::ServiceStatus&& s, const dds::fdds::SampleInfo&) {
        const std::string service = s.service().to_string();
        std::lock_guard<std::mutex> lock(mutex);
        Seen& x = seen[service];
        // One instance up is enough: keep an up instance's report over another's that is not.
        if (is_up(x.health) && !is_up(s.health()) && x.instance != s.instance().to_string()) return;
        x = {s.health(), s.instance().to_string(), s.detail().to_string()};
        changed.notify_all();
      });
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(o->timeout_s);
      std::unique_lock<std::mutex> lock(mutex);
      ok = changed.wait_until(lock, std::chrono::time_point_cast<std::chrono::steady_clock::duration>(deadline), all_up);
      for (const auto& s : wanted) {
        const auto it = seen.find(s);
        if (it == seen.end()) {
          std::fprintf(ok ? stdout : stderr, "%s: no status received\n", s.c_str());
        } else {
          std::fprintf(is_up(it->second.health) ? stdout : stderr, "%s: %s (instance %s%s%s)\n", s.c_str(),
                       svc::health_name(it->second.health), it->second.instance.c_str(), it->second.detail.empty() ? "" : ": ",
                       it->second.detail.c_str());
        }
      }
      if (!ok) {
        std::string missing;
        for (const auto& s : wanted) {
          const auto it = seen.find(s);
          if (it == seen.end() || !is_up(it->second.health)) missing += (missing.empty() ? "" : ", ") + s;
        }
        std::fprintf(stderr, "gaitcast wait-ready: not up after %.1f s on domain %d: %s\n", o->timeout_s, o->domain,
                     missing.c_str());
      }
    }
    runtime::shutdown_fastdds_log();
    return ok ? 0 : 1;
  };
}

}  // namespace gaitcast::cli

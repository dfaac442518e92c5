#pragma once
/// @file status_publisher.hpp
/// @brief Writes the service's ServiceStatus (reliable, transient local, keep last 1).
///
/// Called from the service's status thread only. The destructor writes a final
/// HEALTH_STOPPING sample, so monitors see a clean stop rather than silence.

#include <cstdint>
#include <string>

#include <gaitcastPubSubTypes.h>
#include <nlohmann/json.hpp>

#include "runtime/latency_stats.hpp"
#include "svc/reject_reason.hpp"
#include "dds/writer.hpp"

namespace gaitcast::svc {

/// The counters a service reports; see ServiceStatus in idl/gaitcast.idl.
struct StatusReport {
  msg::HealthState health = msg::HEALTH_OK;
  std::string detail;  ///< truncated to the IDL bound (128)
  std::uint32_t subjects = 0;
  std::uint64_t received = 0;
  std::uint64_t dropped = 0;
  std::uint64_t gaps = 0;
  std::uint64_t missing = 0;
  std::uint64_t decimated = 0;
  std::uint64_t overruns = 0;
  std::uint64_t published = 0;
  runtime::LatencyStats::Summary latency;
};

class StatusPublisher {
 public:
  StatusPublisher(const dds::ParticipantPtr& participant, std::string service, std::string instance);
  ~StatusPublisher();
  StatusPublisher(const StatusPublisher&) = delete;
  StatusPublisher& operator=(const StatusPublisher&) = delete;

  /// `reasons` are listed when non-zero (at most MAX_REASONS, in Reason order).
  void publish(const StatusReport& report, const ReasonCounters& reasons);
  const msg::ServiceStatus& last() const { return sample_; }

 private:
  dds::Topic<msg::ServiceStatusPubSubType> topic_;
  dds::Writer<msg::ServiceStatusPubSubType> writer_;
  msg::ServiceStatus sample_;
  std::int64_t start_mono_ns_;
};

/// A received ServiceStatus as JSON, for tools that report what the services said (the
/// benchmark probe, the soak client): health, detail, every counter, the reject reasons and
/// the latency summary in microseconds.
nlohmann::json status_to_json(const msg::ServiceStatus& s);

/// "starting", "ok", "degraded", "failed", "stopping" ("unknown" otherwise).
const char* health_name(msg::HealthState h);

}  // namespace gaitcast::svc

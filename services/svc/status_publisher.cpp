#include "svc/status_publisher.hpp"

#include <atomic>
#include <cstdio>

#include "runtime/clock.hpp"
#include "dds/topic_names.hpp"
#include "runtime/sd_notify.hpp"

namespace gaitcast::svc {

namespace {

// Under systemd (Type=notify) the process is started once its first up status is out: the
// same moment `gaitcast wait-ready` sees it up (health ok or degraded).
std::atomic<bool> g_told_systemd_ready{false};

void tell_systemd(const char* state) {
  std::string error;
  if (runtime::notify_systemd(state, &error) == runtime::NotifyResult::kFailed) {
    std::fprintf(stderr, "gaitcast: could not notify systemd (%s): %s\n", state, error.c_str());
  }
}

}  // namespace

// Every reason fits one status sample, so no non-zero count is ever left out.
static_assert(static_cast<std::size_t>(Reason::kCount) <= msg::MAX_REASONS, "raise MAX_REASONS in gaitcast.idl");

StatusPublisher::StatusPublisher(const dds::ParticipantPtr& participant, std::string service,
                                 std::string instance)
    : topic_(participant, dds::kServiceStatusTopic),
      writer_(topic_, dds::StreamKind::kStatus),
      start_mono_ns_(runtime::mono_ns()) {
  sample_.service(service);
  sample_.instance(instance);
  sample_.health(msg::HEALTH_STARTING);
  sample_.stamp_ns(start_mono_ns_);
  sample_.wall_stamp_ns(runtime::wall_ns());
  writer_.write(sample_);
}

StatusPublisher::~StatusPublisher() {
  if (g_told_systemd_ready) tell_systemd("STOPPING=1");
  sample_.seq(sample_.seq() + 1);
  sample_.health(msg::HEALTH_STOPPING);
  sample_.detail("stopping");
  sample_.stamp_ns(runtime::mono_ns());
  sample_.wall_stamp_ns(runtime::wall_ns());
  writer_.write(sample_);
  // The process is about to exit: give monitors a moment to acknowledge the last status.
  writer_.get().wait_for_acknowledgments(eprosima::fastrtps::Duration_t(0, 200'000'000));
}

void StatusPublisher::publish(const StatusReport& r, const ReasonCounters& reasons) {
  const std::int64_t now = runtime::mono_ns();
  sample_.seq(sample_.seq() + 1);
  sample_.stamp_ns(now);
  sample_.wall_stamp_ns(runtime::wall_ns());
  sample_.uptime_ns(now - start_mono_ns_);
  sample_.health(r.health);
  sample_.detail(r.detail.substr(0, 128));
  sample_.subjects(r.subjects);
  sample_.received(r.received);
  sample_.rejected(reasons.total());
  sample_.rejected_by_reason().clear();
  for (std::size_t i = 0; i < static_cast<std::size_t>(Reason::kCount); ++i) {
    const auto reason = static_cast<Reason>(i);
    const std::uint64_t n = reasons.get(reason);
    if (n == 0 || sample_.rejected_by_reason().size() >= msg::MAX_REASONS) continue;
    msg::RejectCount rc;
    rc.reason(to_string(reason));
    rc.count(n);
    sample_.rejected_by_reason().push_back(rc);
  }
  sample_.dropped(r.dropped);
  sample_.gaps(r.gaps);
  sample_.missing(r.missing);
  sample_.decimated(r.decimated);
  sample_.overruns(r.overruns);
  sample_.published(r.published);
  sample_.latency_samples(r.latency.samples);
  sample_.latency_p50_ns(r.latency.p50_ns);
  sample_.latency_p99_ns(r.latency.p99_ns);
  sample_.latency_max_ns(r.latency.max_ns);
  writer_.write(sample_);
  if ((r.health == msg::HEALTH_OK || r.health == msg::HEALTH_DEGRADED) && !g_told_systemd_ready.exchange(true)) {
    tell_systemd("READY=1");
  }
}

const char* health_name(msg::HealthState h) {
  switch (h) {
    case msg::HEALTH_STARTING: return "starting";
    case msg::HEALTH_OK: return "ok";
    case msg::HEALTH_DEGRADED: return "degraded";
    case msg::HEALTH_FAILED: return "failed";
    case msg::HEALTH_STOPPING: return "stopping";
  }
  return "unknown";
}

nlohmann::json status_to_json(const msg::ServiceStatus& s) {
  nlohmann::json j;
  j["health"] = static_cast<int>(s.health());
  j["detail"] = s.detail().to_string();
  j["subjects"] = s.subjects();
  j["received"] = s.received();
  j["rejected"] = s.rejected();
  j["rejected_by_reason"] = nlohmann::json::object();
  for (const auto& r : s.rejected_by_reason()) j["rejected_by_reason"][r.reason().to_string()] = r.count();
  j["dropped"] = s.dropped();
  j["gaps"] = s.gaps();
  j["missing"] = s.missing();
  j["decimated"] = s.decimated();
  j["overruns"] = s.overruns();
  j["published"] = s.published();
  j["latency_p50_us"] = static_cast<double>(s.latency_p50_ns()) * 1e-3;
  j["latency_p99_us"] = static_cast<double>(s.latency_p99_ns()) * 1e-3;
  j["latency_max_us"] = static_cast<double>(s.latency_max_ns()) * 1e-3;
  return j;
}

}  // namespace gaitcast::svc

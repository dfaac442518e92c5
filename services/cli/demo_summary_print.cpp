// gaitcast demo-summary's output: the printed report, its JSON and the structural checks.
#include <cmath>

#include "demo_summary.hpp"

namespace gaitcast::demo {

namespace {

constexpr const char* kJointNames[] = {"hip_l", "knee_l", "ankle_l", "hip_r", "knee_r", "ankle_r"};

nlohmann::json spread_json(const Spread& s) { return {{"n", s.n}, {"p50", s.p50}, {"p99", s.p99}, {"max", s.max}}; }

std::string horizon_key(double h) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", h);
  return buf;
}

}  // namespace

void print_summary(const DemoSummary& s, std::FILE* out) {
  const bool joints = s.alignment.from_joints;
  const std::string joint_count = joints ? std::to_string(s.joint_state) : "no (not subscribed)";
  std::fprintf(out, "received over DDS: %s joint_state, %zu gait_state, %zu gait_events (%zu locked), %zu ok horizon replies\n",
               joint_count.c_str(), s.gait_state, s.gait_events, s.locked_events, s.horizon_requests);
  if (s.joint_seq_missing != 0) {
    std::fprintf(out,
                 "  note: %lld of %lld joint_state periods missing %s (bridge ticks skipped as late under CPU load, or "
                 "best-effort samples dropped)\n",
                 static_cast<long long>(s.joint_seq_missing), static_cast<long long>(s.joint_seq_span),
                 joints ? "at the controller" : "in the gait_state stream");
  }
  std::fprintf(out, "time alignment: %s angles vs trial file %.4f deg RMS (max %.4f); filter delay %.3f ms (%s)",
               joints ? "joint_state" : "gait_state", s.alignment.rms_deg, s.alignment.max_deg,
               static_cast<double>(s.alignment.axis.delay_ns) * 1e-6,
               joints ? "from joint_state" : "fitted to gait_state angles");
  if (s.first_lock_s) std::fprintf(out, "; first locked estimate %.2f s after the first sample", *s.first_lock_s);
  std::fprintf(out, "\n");
  if (!s.foot_sensor.empty()) {
    const std::string used = s.sensed_events_used ? std::to_string(*s.sensed_events_used) : "no count (old controller log)";
    std::fprintf(out, "foot sensor: %s; %s sensed events used by the estimator (last GaitState.sensed_events_used)\n",
                 s.foot_sensor.c_str(), used.c_str());
  }
  std::fprintf(out, "gait events, predicted - true event time, %g s before each true event (ms):\n", s.event_lead_s);
  for (GaitEvent kind : kAllEvents) {
    const auto it = s.events.find(kind);
    if (it == s.events.end()) {
      std::fprintf(out, "  %s: no true event of this type evaluated\n", to_string(kind));
      continue;
    }
    const EventErrors& e = it->second;
    std::fprintf(out, "  %s: n %3zu  median %7.1f  IQR %6.1f  p05 %7.1f  p95 %7.1f  |err|>1s %zu\n", to_string(kind), e.n,
                 e.median_ms, e.iqr_ms, e.p05_ms, e.p95_ms, e.beyond_1s);
  }
  std::fprintf(out, "horizon predictions vs the trial's angles (deg; 'hold' = keep the angle measured at the estimate):\n");
  for (const auto& [h, e] : s.horizons) {
    std::fprintf(out, "  %.2f s: knee RMSE %5.2f (median |err| %.2f, hold %5.2f); all joints RMSE %5.2f (hold %5.2f); n %zu\n",
                 h, e.knee_rmse_deg, e.knee_median_abs_deg.value_or(std::nan("")), e.knee_hold_rmse_deg,
                 e.all_joints_rmse_deg, e.all_joints_hold_rmse_deg, e.n);
  }
  if (const auto& c = s.compute_tracking_us) {
    std::fprintf(out, "estimator compute per step (GaitState.compute_ns, locked steps): p50 %.0f us, p99 %.0f us, max %.0f us (n %zu)\n",
                 c->p50, c->p99, c->max, c->n);
  }
  if (s.joint_to_events_ms && s.stamp_to_events_ms) {
    std::fprintf(out,
                 "end-to-end latency (locked events), joint_state written -> gait_events received: p50 %.2f ms, p99 %.2f ms, "
                 "max %.2f ms; from the measurement instant (incl. filter delay): p50 %.2f ms\n",
                 s.joint_to_events_ms->p50, s.joint_to_events_ms->p99, s.joint_to_events_ms->max, s.stamp_to_events_ms->p50);
  }
  if (const auto& r = s.horizon_round_trip_ms) {
    std::fprintf(out, "horizon request round trip: p50 %.2f ms, p99 %.2f ms (n %zu)\n", r->p50, r->p99, r->n);
  }
}

nlohmann::json summary_to_json(const DemoSummary& s) {
  using nlohmann::json;
  json j;
  j["trial"] = s.trial;
  j["received"] = {{"joint_state", s.joint_state}, {"gait_state", s.gait_state}, {"gait_events", s.gait_events},
                   {"horizon_rows", s.horizon_rows}};
  j["alignment"] = {{"joint_vs_trial_rms_deg", s.alignment.rms_deg},
                    {"joint_vs_trial_max_deg", s.alignment.max_deg},
                    {"filter_delay_ms", static_cast<double>(s.alignment.axis.delay_ns) * 1e-6},
                    {"delay", s.alignment.from_joints ? "from joint_state" : "fitted to gait_state angles"}};
  j["events"] = json::object();
  for (const auto& [kind, e] : s.events) {
    j["events"][to_string(kind)] = {{"n", e.n}, {"median_ms", e.median_ms}, {"iqr_ms", e.iqr_ms},
                                    {"p05_ms", e.p05_ms}, {"p95_ms", e.p95_ms}, {"beyond_1s", e.beyond_1s}};
  }
  j["horizons"] = json::object();
  for (const auto& [h, e] : s.horizons) {
    json per_joint;
    for (std::size_t c = 0; c < 6; ++c) per_joint[kJointNames[c]] = e.per_joint_rmse_deg[c];
    j["horizons"][horizon_key(h)] = {
        {"n", e.n}, {"knee_rmse_deg", e.knee_rmse_deg},
        {"knee_median_abs_deg", e.knee_median_abs_deg ? json(*e.knee_median_abs_deg) : json(nullptr)},
        {"knee_hold_rmse_deg", e.knee_hold_rmse_deg}, {"all_joints_rmse_deg", e.all_joints_rmse_deg},
        {"all_joints_hold_rmse_deg", e.all_joints_hold_rmse_deg}, {"per_joint_rmse_deg", per_joint}};
  }
  j["compute_us"] = json::object();
  if (s.compute_tracking_us) j["compute_us"]["tracking"] = spread_json(*s.compute_tracking_us);
  if (s.compute_all_us) j["compute_us"]["all_solves"] = spread_json(*s.compute_all_us);
  j["latency_ms"] = json::object();
  if (s.joint_to_events_ms) j["latency_ms"]["joint_write_to_events_received"] = spread_json(*s.joint_to_events_ms);
  if (s.stamp_to_events_ms) j["latency_ms"]["stamp_to_events_received"] = spread_json(*s.stamp_to_events_ms);
  if (s.horizon_round_trip_ms) j["latency_ms"]["horizon_round_trip"] = spread_json(*s.horizon_round_trip_ms);
  j["joint_seq_span"] = s.joint_seq_span;
  j["joint_seq_missing"] = s.joint_seq_missing;
  j["locked_events"] = s.locked_events;
  j["foot_sensor"] = s.foot_sensor.empty() ? json(nullptr) : json(s.foot_sensor);
  j["sensed_events_used"] = s.sensed_events_used ? json(*s.sensed_events_used) : json(nullptr);
  j["first_lock_s"] = s.first_lock_s ? json(*s.first_lock_s) : json(nullptr);
  return j;
}

std::optional<std::string> summary_problem(const DemoSummary& s) {
  if (s.locked_events == 0) return "no locked gait_events arrived";
  if (!(s.alignment.rms_deg < 0.01)) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g", s.alignment.rms_deg);
    return std::string("joint_state/gait_state angles do not match the trial file at the mapped times (") + buf +
           " deg RMS): wrong trial, rate or speed, or a bridge change";
  }
  if (s.events.empty()) return "no true event could be compared with a locked prediction";
  if (s.horizons.empty()) return "no ok horizon reply could be compared with the trial";
  return std::nullopt;
}

}  // namespace gaitcast::demo

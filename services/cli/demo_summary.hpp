#pragma once
/// @file demo_summary.hpp
/// @brief `gaitcast demo-summary`: compares what gaitcast-demo-logger received over DDS with
/// the truth of the trial the encoder-bridge replayed (deploy/demo, docs/deployment.md).
///
/// Time alignment (G60): the bridge reads the trial at tick k = seq - 1, trial time
/// k * speed / rate, and stamps the sample source_delay_ns earlier with the angle interpolated
/// linearly between two ticks back to that instant. So a stamp s maps to trial time
///   t(s) = ((seq0 - 1) / rate - delay0) * speed + (s - stamp0) * speed
/// from any received JointState (seq0, stamp0, delay0). Without joints.csv the anchor is a
/// locked GaitState (joint_seq, stamp, its angles) and the delay is fitted to its angles.
/// Statistics: type-7 quantiles (validation::quantile_sorted), as the paper's Fig. 6.

#include <array>
#include <cstdint>
#include <cstdio>
#include <map>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "data/trial_resampler.hpp"
#include "demo_log.hpp"

namespace gaitcast::demo {

struct SummaryOptions {
  double rate_hz = 0.0;        ///< bridge.rate_hz
  double speed = 1.0;          ///< bridge.speed
  double event_lead_s = 0.2;   ///< events are evaluated this long before they happen
  std::string foot_sensor;     ///< what fed gaitcast/sensed_events, for the printout
};

/// Stamp -> trial time from the first sample (G60).
struct TimeAxis {
  double rate_hz = 0.0, speed = 1.0;
  std::int64_t seq0 = 0, stamp0 = 0, delay_ns = 0;
  double base_s() const { return ((static_cast<double>(seq0) - 1.0) / rate_hz - static_cast<double>(delay_ns) * 1e-9) * speed; }
  double trial_time(std::int64_t stamp_ns) const { return base_s() + static_cast<double>(stamp_ns - stamp0) * 1e-9 * speed; }
};

/// What the bridge published for trial time t (unwrapped): the trial read at its ticks, every
/// `step` s of trial time, and interpolated linearly between two ticks (joint_pipeline.cpp).
double bridge_angle_rad(const TrialResampler& trial, double t, int channel, double step);

struct Alignment {
  TimeAxis axis;
  bool from_joints = false;     ///< anchor and delay from joints.csv (else fitted to gait_state)
  double rms_deg = 0.0, max_deg = 0.0;  ///< received angles vs bridge_angle_rad at the mapped times
};
/// Throws DemoInputError when neither joints.csv nor a locked gait_state can anchor the axis.
Alignment align(const TrialResampler& trial, const DemoLogs& logs, const SummaryOptions& options);

/// n, median, p50/p99/max in the unit they are reported in.
struct Spread {
  std::size_t n = 0;
  double p50 = 0.0, p99 = 0.0, max = 0.0;
};
struct EventErrors {  ///< predicted - true event time, ms
  std::size_t n = 0, beyond_1s = 0;
  double median_ms = 0.0, iqr_ms = 0.0, p05_ms = 0.0, p95_ms = 0.0;
};
struct HorizonErrors {  ///< predicted (or held) angle - trial angle at the target instant, deg
  std::size_t n = 0;
  double knee_rmse_deg = 0.0, knee_hold_rmse_deg = 0.0, all_joints_rmse_deg = 0.0, all_joints_hold_rmse_deg = 0.0;
  std::optional<double> knee_median_abs_deg;
  std::array<double, 6> per_joint_rmse_deg{};
};

struct DemoSummary {
  std::string trial;
  std::size_t joint_state = 0, gait_state = 0, gait_events = 0, horizon_rows = 0;  ///< rows received
  std::size_t locked_events = 0, horizon_requests = 0;
  Alignment alignment;
  double event_lead_s = 0.0;
  std::map<GaitEvent, EventErrors> events;  ///< only the kinds with at least one evaluated event
  std::map<double, HorizonErrors> horizons;
  std::optional<Spread> compute_tracking_us, compute_all_us;
  std::optional<Spread> joint_to_events_ms, stamp_to_events_ms, horizon_round_trip_ms;
  std::int64_t joint_seq_span = 0, joint_seq_missing = 0;
  std::string foot_sensor;
  std::optional<std::int64_t> sensed_events_used;
  std::optional<double> first_lock_s;
};

DemoSummary summarize(const TrialResampler& trial, const DemoLogs& logs, const SummaryOptions& options);

/// The report deploy/demo prints.
void print_summary(const DemoSummary& s, std::FILE* out);
nlohmann::json summary_to_json(const DemoSummary& s);
/// Structural checks, so that a broken pipeline cannot end in a plausible-looking summary: the
/// first failed one's message, or nothing.
std::optional<std::string> summary_problem(const DemoSummary& s);

}  // namespace gaitcast::demo

// gaitcast demo-summary's numbers: events, horizon errors, compute time, latency.
#include "demo_summary.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <vector>

#include "validation/statistics.hpp"

namespace gaitcast::demo {

namespace {

using validation::quantile_sorted;

std::vector<double> sorted(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v;
}

double rmse(const std::vector<double>& xs) {
  if (xs.empty()) return std::nan("");
  double s = 0.0;
  for (double x : xs) s += x * x;
  return std::sqrt(s / static_cast<double>(xs.size()));
}

std::optional<Spread> spread(const std::vector<double>& xs, double scale) {
  if (xs.empty()) return std::nullopt;
  const std::vector<double> v = sorted(xs);
  return Spread{v.size(), scale * quantile_sorted(v, 0.5), scale * quantile_sorted(v, 0.99), scale * v.back()};
}

std::vector<std::size_t> locked_rows(const CsvTable& t) {
  const std::size_t locked = t.column("locked");
  std::vector<std::size_t> rows;
  for (std::size_t r = 0; r < t.rows(); ++r)
    if (t.text(r, locked) == "1") rows.push_back(r);
  return rows;
}

/// Each true event against the locked GaitEvents nearest to event_lead before it (Fig. 6).
std::map<GaitEvent, EventErrors> event_errors(const TrialResampler& trial, const CsvTable& ev,
                                              const std::vector<std::size_t>& locked, const TimeAxis& axis,
                                              const SummaryOptions& o) {
  const std::size_t stamp = ev.column("stamp_ns");
  std::vector<std::pair<double, std::size_t>> at;  // (wrapped trial time, row), sorted by time
  for (std::size_t r : locked) at.emplace_back(trial.wrap(axis.trial_time(ev.integer(r, stamp))), r);
  std::stable_sort(at.begin(), at.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  // The estimate nearest to the instant must be within one and a half bridge periods of it.
  const double max_gap = 1.5 / o.rate_hz * o.speed + 0.011;
  std::map<GaitEvent, std::vector<double>> errors;
  const Trial& t = trial.trial();
  for (const EventMark& m : t.events) {
    const double te = m.time_s - t.time_s(0);
    const double target = te - o.event_lead_s;
    if (target < 0) continue;
    const auto k = static_cast<std::size_t>(
        std::lower_bound(at.begin(), at.end(), target, [](const auto& a, double x) { return a.first < x; }) - at.begin());
    std::optional<std::size_t> best;
    for (std::size_t cand : {k - 1, k}) {  // k - 1 wraps to a huge index for k = 0: skipped
      if (cand < at.size() && (!best || std::abs(at[cand].first - target) < std::abs(at[*best].first - target))) best = cand;
    }
    if (!best || std::abs(at[*best].first - target) > max_gap) continue;
    const std::string col = std::string(m.leg == Leg::Left ? "L" : "R") + "_" + to_string(m.event) + "_t";
    const std::size_t c = ev.column(col);
    if (ev.text(at[*best].second, c).empty()) continue;
    const double predicted = at[*best].first + ev.number(at[*best].second, c) * o.speed;
    errors[m.event].push_back(predicted - te);
  }
  std::map<GaitEvent, EventErrors> out;
  for (auto& [kind, xs] : errors) {
    const std::vector<double> v = sorted(xs);
    EventErrors e;
    e.n = v.size();
    e.median_ms = 1e3 * quantile_sorted(v, 0.5);
    e.iqr_ms = 1e3 * (quantile_sorted(v, 0.75) - quantile_sorted(v, 0.25));
    e.p05_ms = 1e3 * quantile_sorted(v, 0.05);
    e.p95_ms = 1e3 * quantile_sorted(v, 0.95);
    e.beyond_1s = static_cast<std::size_t>(std::count_if(v.begin(), v.end(), [](double x) { return std::abs(x) > 1.0; }));
    out[kind] = e;
  }
  return out;
}

/// Predicted angles vs the trial's at the target instant, next to holding the angle measured at
/// the estimate's stamp (the naive baseline).
std::map<double, HorizonErrors> horizon_errors(const TrialResampler& trial, const CsvTable& rp, const TimeAxis& axis) {
  struct Errors {
    std::array<std::vector<double>, 6> pred, hold;
  };
  std::map<double, Errors> by_horizon;
  if (!rp.empty()) {
    const std::size_t status = rp.column("status"), horizon = rp.column("horizon_s");
    const std::size_t state_stamp = rp.column("state_stamp_ns"), target_stamp = rp.column("target_stamp_ns");
    std::array<std::size_t, 6> angle{};
    for (int c = 0; c < 6; ++c) angle[static_cast<std::size_t>(c)] = rp.column("angle" + std::to_string(c));
    const double period = trial.period_s();
    for (std::size_t r = 0; r < rp.rows(); ++r) {
      if (rp.text(r, status) != "0") continue;
      double ts = axis.trial_time(rp.integer(r, state_stamp)), tt = axis.trial_time(rp.integer(r, target_stamp));
      if (trial.loop()) {
        if (std::floor(ts / period) != std::floor(tt / period)) continue;  // the replay restarts in between
        ts = trial.wrap(ts);
        tt = trial.wrap(tt);
      } else if (!(ts >= 0.0 && ts <= trial.last_s() && tt >= 0.0 && tt <= trial.last_s())) {
        continue;
      }
      Errors& e = by_horizon[rp.number(r, horizon)];
      for (std::size_t c = 0; c < 6; ++c) {
        if (rp.text(r, angle[c]).empty()) continue;  // no angle measured on this channel
        const double truth = kRadToDeg * trial.angle_rad(tt, static_cast<int>(c));
        e.pred[c].push_back(kRadToDeg * rp.number(r, angle[c]) - truth);
        e.hold[c].push_back(kRadToDeg * trial.angle_rad(ts, static_cast<int>(c)) - truth);
      }
    }
  }
  std::map<double, HorizonErrors> out;
  for (const auto& [h, e] : by_horizon) {
    auto joined = [](const std::array<std::vector<double>, 6>& v, std::initializer_list<std::size_t> channels) {
      std::vector<double> all;
      for (std::size_t c : channels) all.insert(all.end(), v[c].begin(), v[c].end());
      return all;
    };
    const std::vector<double> knee = joined(e.pred, {1, 4});
    HorizonErrors x;
    x.n = e.pred[1].size();
    x.knee_rmse_deg = rmse(knee);
    x.knee_hold_rmse_deg = rmse(joined(e.hold, {1, 4}));
    x.all_joints_rmse_deg = rmse(joined(e.pred, {0, 1, 2, 3, 4, 5}));
    x.all_joints_hold_rmse_deg = rmse(joined(e.hold, {0, 1, 2, 3, 4, 5}));
    if (!knee.empty()) {
      std::vector<double> abs_knee;
      for (double k : knee) abs_knee.push_back(std::abs(k));
      x.knee_median_abs_deg = quantile_sorted(sorted(abs_knee), 0.5);
    }
    for (std::size_t c = 0; c < 6; ++c) x.per_joint_rmse_deg[c] = rmse(e.pred[c]);
    out[h] = x;
  }
  return out;
}

}  // namespace

DemoSummary summarize(const TrialResampler& trial, const DemoLogs& logs, const SummaryOptions& o) {
  DemoSummary s;
  s.trial = trial.trial().path;
  s.joint_state = logs.joints.rows();
  s.gait_state = logs.states.rows();
  s.gait_events = logs.events.rows();
  s.horizon_rows = logs.replies.rows();
  s.event_lead_s = o.event_lead_s;
  s.foot_sensor = o.foot_sensor;
  s.alignment = align(trial, logs, o);
  const TimeAxis& axis = s.alignment.axis;

  const CsvTable& ev = logs.events;
  const std::vector<std::size_t> locked = locked_rows(ev);
  s.locked_events = locked.size();
  s.events = event_errors(trial, ev, locked, axis, o);
  s.horizons = horizon_errors(trial, logs.replies, axis);

  const CsvTable& st = logs.states;
  const std::size_t compute = st.column("compute_ns");
  std::vector<double> tracking, all_solves;
  for (std::size_t r : locked_rows(st)) tracking.push_back(static_cast<double>(st.integer(r, compute)));
  for (std::size_t r = 0; r < st.rows(); ++r)
    if (st.integer(r, compute) > 0) all_solves.push_back(static_cast<double>(st.integer(r, compute)));
  s.compute_tracking_us = spread(tracking, 1e-3);
  s.compute_all_us = spread(all_solves, 1e-3);

  // Locked events only: they come from a fresh measurement; the estimates published while the
  // estimator bridges a gap carry the last JointState's publication time and grow older.
  std::vector<double> e2e, age;
  const std::size_t recv = ev.column("recv_mono_ns"), publish = ev.column("joint_publish_mono_ns");
  const std::size_t stamp = ev.column("stamp_ns");
  for (std::size_t r : locked) {
    e2e.push_back(static_cast<double>(ev.integer(r, recv) - ev.integer(r, publish)));
    age.push_back(static_cast<double>(ev.integer(r, recv) - ev.integer(r, stamp)));
  }
  s.joint_to_events_ms = spread(e2e, 1e-6);
  s.stamp_to_events_ms = spread(age, 1e-6);
  const CsvTable& rp = logs.replies;
  if (!rp.empty()) {
    std::map<std::string, double> rtt;  // one per request: a reply has a row per horizon
    const std::size_t id = rp.column("request_id"), rrecv = rp.column("recv_mono_ns"), req = rp.column("request_mono_ns");
    for (std::size_t r = 0; r < rp.rows(); ++r)
      rtt[rp.text(r, id)] = static_cast<double>(rp.integer(r, rrecv) - rp.integer(r, req));
    std::vector<double> v;
    for (const auto& kv : rtt) v.push_back(kv.second);
    s.horizon_requests = v.size();
    s.horizon_round_trip_ms = spread(v, 1e-6);
  }

  const CsvTable& seq_table = logs.joints.empty() ? st : logs.joints;
  const std::size_t seq = seq_table.column(logs.joints.empty() ? "joint_seq" : "seq");
  std::set<std::int64_t> seqs;
  for (std::size_t r = 0; r < seq_table.rows(); ++r) seqs.insert(seq_table.integer(r, seq));
  s.joint_seq_span = *seqs.rbegin() - *seqs.begin() + 1;
  s.joint_seq_missing = s.joint_seq_span - static_cast<std::int64_t>(seqs.size());
  if (st.has_column("sensed_events_used")) {
    const std::size_t used = st.column("sensed_events_used");
    for (std::size_t r = 0; r < st.rows(); ++r) {
      if (st.text(r, used).empty()) continue;
      const std::int64_t u = st.integer(r, used);
      s.sensed_events_used = std::max(s.sensed_events_used.value_or(u), u);
    }
  }
  if (!locked.empty()) {
    const std::int64_t first = logs.joints.empty() ? st.integer(0, st.column("stamp_ns"))
                                                   : logs.joints.integer(0, logs.joints.column("stamp_ns"));
    s.first_lock_s = axis.trial_time(ev.integer(locked[0], stamp)) - axis.trial_time(first);
  }
  return s;
}

}  // namespace gaitcast::demo

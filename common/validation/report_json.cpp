// metrics.json: the shape (protocol, subjects, trials, strides, instants, excluded,
// trajectory, events, baseline, phase_rmse_pct, interval_coverage_95, step_time_us) plus the
// warm-up block, every event rule, the Fig. 7 ratios and the configuration echo.
#include <cmath>

#include "validation/peers/peer_report.hpp"
#include "validation/report.hpp"

namespace gaitcast::validation {

namespace {

using nlohmann::json;

json trajectory_json(const TrajectoryErrors& t) {
  json j = json::object();
  for (Joint jt : kAllJoints)
    for (Signal s : kAllSignals)
      for (int h = 0; h < kHorizons; ++h) {
        const Moments& m = t.at(jt, s, h);
        j[to_string(jt)][to_string(s)][horizon_key(h)] = {{"mean_pct", m.mean()}, {"std_pct", m.std()}, {"n", m.n()}};
      }
  return j;
}

json events_json(const MetricBlock& b, int rule) {
  json j = json::object();
  for (GaitEvent ev : kAllEvents) {
    const EventSummary s = summarize_event_errors(b.event_errors_ms(rule, ev));
    if (s.n == 0) continue;  // a data set without this event: absent, not zero
    j[to_string(ev)] = {{"median_ms", s.median_ms}, {"q25_ms", s.q25_ms},   {"q75_ms", s.q75_ms},
                        {"p05_ms", s.p05_ms},       {"p95_ms", s.p95_ms},   {"iqr_ms", s.iqr_ms()},
                        {"n", s.n},                 {"outliers_over_1s", s.outliers_over_1s}};
  }
  return j;
}

json events_by_rule_json(const MetricBlock& b) {
  json j = json::object();
  for (int r = 0; r < kRules; ++r) j[rule_key(r)] = events_json(b, r);
  return j;
}

json coverage_json(const MetricBlock& b, int rule) {
  return {{"angle", b.angle_coverage.fraction()},
          {"velocity", b.velocity_coverage.fraction()},
          {"events", b.event_coverage[static_cast<std::size_t>(rule)].fraction()},
          {"n", {{"angle", b.angle_coverage.n}, {"velocity", b.velocity_coverage.n},
                 {"events", b.event_coverage[static_cast<std::size_t>(rule)].n}}}};
}

json step_json(const std::vector<float>& us) {
  const StepTimeSummary s = summarize_step_times(us);
  return {{"p50", s.p50_us}, {"p99", s.p99_us}, {"max", s.max_us}, {"mean", s.mean_us}, {"n", s.n}};
}

/// Everything about one model's main (or warm-up) block.
json block_json(const MetricBlock& b, int rule) {
  return {{"instants", b.instants},
          {"trajectory", trajectory_json(b.trajectory)},
          {"events", events_json(b, rule)},
          {"events_by_rule", events_by_rule_json(b)},
          {"phase_rmse_pct", b.phase_rmse_pct()},
          {"interval_coverage_95", coverage_json(b, rule)}};
}

json ratios_json(const ModelRun& lat, const ModelRun& base, int rule) {
  json j;
  for (Joint jt : kAllJoints)
    for (Signal s : kAllSignals)
      for (int h = 0; h < kHorizons; ++h)
        j["trajectory_std"][to_string(jt)][to_string(s)][horizon_key(h)] =
            lat.main.trajectory.at(jt, s, h).std() / base.main.trajectory.at(jt, s, h).std();
  j["events_iqr"] = json::object();
  for (GaitEvent ev : kAllEvents) {
    const EventSummary a = summarize_event_errors(lat.main.event_errors_ms(rule, ev));
    const EventSummary b = summarize_event_errors(base.main.event_errors_ms(rule, ev));
    if (a.n > 0 && b.n > 0) j["events_iqr"][to_string(ev)] = a.iqr_ms() / b.iqr_ms();
  }
  return j;
}

json calibration_json(const UncertaintyCalibration& c) {
  if (!c.calibrated()) return nullptr;
  json ev = json::object();
  for (GaitEvent e : kAllEvents) ev[to_string(e)] = c.event[static_cast<std::size_t>(e)];
  return {{"angle_std_scale", c.angle}, {"velocity_std_scale", c.velocity}, {"event_std_scale", ev}, {"folds", c.folds},
          {"samples", c.samples}};
}

json event_sensor_json(const EventSensorConfig& s) {
  if (!s.enabled()) return nullptr;
  json events = json::array();
  for (GaitEvent ev : s.events) events.push_back(to_string(ev));
  return {{"events", events}, {"delay_ms", s.delay_s * 1e3}, {"jitter_ms", s.jitter_s * 1e3}, {"miss", s.miss},
          {"false_rate_hz", s.false_rate_hz}, {"seed", s.seed}};
}

json config_json(const ValidationConfig& c) {
  const EstimatorConfig& e = c.run.estimator;
  return {{"estimator",
           {{"formulation", to_string(e.formulation)}, {"window", e.window}, {"sample_time_s", e.sample_time_s},
            {"q_v", e.q_v}, {"q_s", e.q_s}, {"q_x", e.q_x}, {"latent_bound", e.latent_bound},
            {"v_min", e.v_min}, {"v_max", e.v_max}, {"ds_min", e.ds_min}, {"ds_max", e.ds_max},
            {"max_evaluations", e.max_evaluations}, {"adapt_q_factor", e.adapt_q_factor},
            {"adapt_nis_per_dof", e.adapt_nis_per_dof}, {"adapt_ratio", e.adapt_ratio},
            {"velocity_noise_std", e.velocity_noise_std}, {"init_window_s", e.init_window_s}}},
          {"predictor", {{"default_rule", to_string(c.run.predictor.rule)}, {"grace", c.run.predictor.grace}}},
          {"input", {{"mode", to_string(c.run.input)}, {"diff_cutoff_hz", c.run.diff_cutoff_hz}}},
          {"measured_filter", {{"cutoff_hz", c.run.filter.cutoff_hz}, {"order", c.run.filter.order}}},
          {"training", {{"modes", c.training.modes}, {"points", c.training.points}, {"harmonics", c.training.harmonics}}},
          {"baseline_q_factor", c.baseline_q_factor},
          {"event_sensor", event_sensor_json(c.run.event_sensor)},
          {"calibration", {{"folds", c.calibration.folds}, {"target", c.calibration.target}}},
          {"jobs", c.jobs},
          // Scored only after each trial's first calibration_walk_s (personalize adapts from them).
          {"calibration_walk_s", c.calibration_walk_s},
          {"adaptation", {{"prior_strides", c.adaptation.prior_strides}, {"recenter_latent", c.adaptation.recenter_latent}}}};
}

}  // namespace

json metrics_json(const ValidationResult& res) {
  const int rule = static_cast<int>(res.config.run.predictor.rule);
  json j;
  j["protocol"] = to_string(res.protocol);
  j["subjects"] = res.subjects;
  int evaluated = 0;
  for (const TrialInfo& t : res.trials) evaluated += t.failure.empty() ? 1 : 0;
  j["trials"] = evaluated;
  j["strides"] = res.strides;
  j["instants"] = res.latent.main.instants;
  json excl = json::object();
  for (const auto& [k, n] : res.data_excluded) excl[k] = n;
  for (const auto& [k, n] : res.latent.excluded) excl[k] = n;
  if (res.latent.trials_never_locked > 0) excl["trials_never_locked"] = res.latent.trials_never_locked;
  j["excluded"] = excl;
  j["trajectory"] = trajectory_json(res.latent.main.trajectory);
  j["events"] = events_json(res.latent.main, rule);
  j["events_by_rule"] = events_by_rule_json(res.latent.main);
  j["default_event_rule"] = rule_key(rule);
  j["phase_rmse_pct"] = res.latent.main.phase_rmse_pct();
  j["interval_coverage_95"] = coverage_json(res.latent.main, rule);
  j["step_time_us"] = step_json(res.latent.step_us);
  j["step_time_us_tracking"] = step_json(res.latent.step_us_tracking);
  j["warmup"] = block_json(res.latent.warmup, rule);
  json base = block_json(res.baseline.main, rule);
  json bexcl = json::object();
  for (const auto& [k, n] : res.baseline.excluded) bexcl[k] = n;
  base["excluded"] = bexcl;
  base["step_time_us"] = step_json(res.baseline.step_us);
  base["step_time_us_tracking"] = step_json(res.baseline.step_us_tracking);
  base["reinitializations"] = res.baseline.reinitializations;
  base["warmup"] = block_json(res.baseline.warmup, rule);
  j["baseline"] = base;
  j["ratios_latent_over_baseline"] = ratios_json(res.latent, res.baseline, rule);
  j["peers"] = peers_json(res, rule);
  j["reinitializations"] = res.latent.reinitializations;
  j["sensed_events"] = res.latent.sensed_events;
  j["modes"] = res.latent_modes;
  j["config"] = config_json(res.config);
  if (!res.model_path.empty()) j["model"] = res.model_path;
  if (res.protocol != Protocol::Loso) j["model_calibration"] = calibration_json(res.model_calibration);
  j["wall_time_s"] = res.wall_s;
  json folds = json::array();
  for (const Fold& f : res.folds) {
    int leaked = 0;
    for (const auto& p : f.training_files)
      if (subject_id_from_path(p) == f.held_out) ++leaked;
    folds.push_back({{"held_out", f.held_out}, {"train_trials", f.train.size()}, {"test_trials", f.test.size()},
                     {"training_files", f.training_files.size()}, {"training_files_of_held_out_subject", leaked},
                     {"calibration", calibration_json(f.calibration)}});
  }
  j["folds"] = folds;
  double delay = 0.0;
  for (const TrialInfo& t : res.trials) delay = std::max(delay, t.input_delay_s);
  j["input_delay_s_max"] = delay;
  if (res.figure_trial >= 0) j["figure_trial"] = res.trials[static_cast<std::size_t>(res.figure_trial)].name;
  return j;
}

}  // namespace gaitcast::validation

#include "estimator/estimator_service_config.hpp"

#include <limits>

#include "dds/message_bounds.hpp"

namespace gaitcast::estimator {

void add_keys(runtime::ConfigSchema& s, EstimatorServiceConfig& c) {
  runtime::StringRule path;
  s.add_string("estimator.model", &c.model, path, "Gait model file (JSON from `gaitcast train`); required");
  s.add_double("estimator.rate_hz", &c.rate_hz, 10.0, 500.0, "Hz",
               "Steps per second and subject; faster inputs are decimated (mhe sample time = 1/rate)");
  s.add_int("estimator.max_subjects", &c.max_subjects, 1, 4096, "subjects", "Subjects served at once; more are rejected (subject_limit)");
  s.add_int("estimator.workers", &c.workers, 0, 64, "threads", "Worker threads; 0 = one per core");
  s.add_double("estimator.max_steps_per_s", &c.max_steps_per_s, 0.0, 1e7, "steps/s",
               "MHE steps started per second, all subjects together; above it every subject is decimated evenly (0 = no limit)");
  s.add_int("estimator.inbox_depth", &c.inbox_depth, 1, 1024, "samples", "Queued samples per subject before the oldest is dropped");
  s.add_double("estimator.bridge_max_s", &c.bridge_max_s, 0.0, 10.0, "s",
               "Bridge sensor gaps by prediction for at most this long after the last locked estimate (0 = never)");
  s.add_double("estimator.frozen_after_s", &c.frozen_after_s, 0.0, 10.0, "s",
               "Mask a channel whose angle stays bit-identical this long while others move (stuck encoder); 0 = off");
  s.add_double("estimator.gap_after_s", &c.gap_after_s, 0.001, 1.0, "s",
               "A subject silent this long gets predicted states (bridging_gap) every period");
  s.add_int("estimator.ownership_strength", &c.common.ownership_strength, 0, 2147483647, "",
            "With dds.ownership = exclusive: this instance's strength; the primary the higher, its standby lower (G32)");
  s.add_double("estimator.takeover_hold_s", &c.takeover_hold_s, 0.0, 60.0, "s",
               "With dds.ownership = exclusive: publish a subject only once locked this long (G32), so a returning "
               "primary does not displace the standby's stream with an unconverged estimate");
  s.add_double("estimator.monitor_hz", &c.monitor_hz, 0.0, 100.0, "Hz",
               "Rate of each subject's decimated copy on gaitcast/monitor/gait_state, for viewers such as the "
               "dashboard (G55); 0 = off");
  s.add_double("estimator.subject_timeout_s", &c.subject_timeout_s, 1.0, 86400.0, "s", "Forget a subject after this long without samples");
  runtime::StringRule id;
  id.max_length = dds::kMaxIdLength;
  id.allow_empty = false;
  id.id_chars = true;
  s.add_string_list("shard.subjects", &c.shard_subjects, 1000, id, "Serve only these subject ids (DDS content filter); empty = all");
  runtime::StringRule pattern;
  pattern.max_length = dds::kMaxIdLength;
  s.add_string("shard.pattern", &c.shard_pattern, pattern, "Serve only ids matching this SQL LIKE pattern ('%' = any, '_' = one char)");

  EstimatorConfig& m = c.mhe;
  runtime::StringRule formulation;
  formulation.choices = {"condensed", "full"};
  s.add_string("mhe.formulation", &c.mhe_formulation, formulation, "MHE posed over the oldest state (condensed) or every state (full, paper)");
  s.add_int("mhe.window", &m.window, 1, 200, "samples", "N, samples in the window (Table II)");
  const double inf = std::numeric_limits<double>::max();
  s.add_double("mhe.velocity_noise_std", &m.velocity_noise_std, 0.0, 9.99, "rad/s",
               "Sensor noise on the velocities, added to the model's R (eq. 30)");
  s.add_double("mhe.q_v", &m.q_v, 1e-15, 1.0, "s^-2", "Process noise of v per sample (Table II)");
  s.add_double("mhe.q_s", &m.q_s, 1e-15, 1.0, "cycles^2", "Process noise of s_l, s_r per sample");
  s.add_double("mhe.q_x", &m.q_x, 1e-15, 1.0, "", "Process noise of each x* per sample");
  s.add_double("mhe.latent_bound", &m.latent_bound, 1e-3, 100.0, "", "|x*_i| bound (eq. 22)");
  s.add_double("mhe.v_min", &m.v_min, 1e-3, 9.99, "1/s", "Lower bound on v (eq. 23)");
  s.add_double("mhe.v_max", &m.v_max, 1e-3, 9.99, "1/s", "Upper bound on v (eq. 23)");
  s.add_double("mhe.ds_min", &m.ds_min, 1e-3, 0.999, "cycles", "Lower bound on s_l - s_r (eq. 24)");
  s.add_double("mhe.ds_max", &m.ds_max, 1e-3, 0.999, "cycles", "Upper bound on s_l - s_r (eq. 24)");
  s.add_int("mhe.max_evaluations", &m.max_evaluations, 1, 100000, "evaluations", "Objective evaluations per step (real-time cap)");
  s.add_int("mhe.max_evaluations_full", &m.max_evaluations_full, 1, 100000, "evaluations",
            "The same cap for the full formulation");
  s.add_double("mhe.ftol_rel", &m.ftol_rel, 0.0, 1.0, "", "Relative cost tolerance");
  s.add_double("mhe.xtol_rel", &m.xtol_rel, 0.0, 1.0, "", "Relative state tolerance");
  s.add_double("mhe.init_window_s", &m.init_window_s, 1e-3, 5.0, "s", "Start-up buffer length");
  s.add_int("mhe.init_phase_grid", &m.init_phase_grid, 4, 360, "points", "Start-up phase grid");
  s.add_int("mhe.init_speed_grid", &m.init_speed_grid, 1, 50, "points", "Start-up speed grid");
  s.add_int("mhe.init_candidates", &m.init_candidates, 1, 18000, "candidates", "Grid candidates refined at start-up");
  s.add_double("mhe.init_sigma_ds", &m.init_sigma_ds, 1e-9, 1.0, "cycles", "Prior std of s_l - s_r after start-up");
  s.add_double("mhe.walking_rms_fraction", &m.walking_rms_fraction, 0.0, 0.999, "", "Velocity RMS fraction of the model's that counts as walking");
  s.add_int("mhe.nis_window", &m.nis_window, 1, 10000, "samples", "Samples of the windowed conformance statistic");
  s.add_double("mhe.divergence_nis_per_dof", &m.divergence_nis_per_dof, 1e-3, inf, "", "Windowed NIS/dof above this is non-conforming");
  s.add_int("mhe.divergence_steps", &m.divergence_steps, 1, 1000000, "steps", "Non-conforming steps before re-initializing");
  s.add_double("mhe.divergence_ratio", &m.divergence_ratio, 1.0, 100.0, "x",
               "Non-conforming only above this times the subject's own NIS level (capped at divergence_nis_per_dof); 1 = fixed threshold");
  s.add_double("mhe.adapt_nis_per_dof", &m.adapt_nis_per_dof, 1e-3, inf, "", "Windowed NIS/dof above this inflates the process noise");
  s.add_double("mhe.adapt_q_factor", &m.adapt_q_factor, 1.0, 1e6, "x", "Process noise inflation factor (1 = off)");
  s.add_double("mhe.adapt_max_s", &m.adapt_max_s, 1e-3, 3600.0, "s", "Longest inflation; a NIS level still high after it is the new baseline");
  s.add_double("mhe.gap_reset_s", &m.gap_reset_s, 1e-3, 3600.0, "s", "A gap longer than this re-initializes the estimator");
  s.add_double("mhe.event_sigma", &m.event_sigma, 1e-9, 1.0, "cycles", "Extra std of event measurements");

  // Sensed gait events (gaitcast/sensed_events): screening and fusion (docs/method.md G8, G9, G30).
  SensedEventConfig& e = m.sensed;
  s.add_double("sensed_events.clock_window_s", &c.event_clock_window_s, 0.5, 3600.0, "s",
               "Events stamped further than this from the subject's newest joint_state are refused (event_clock_mismatch, G30)");
  s.add_int("sensed_events.inbox_depth", &c.event_inbox_depth, 1, 1024, "events",
            "Queued sensed events per subject before the oldest is dropped");
  s.add_double("sensed_events.max_age_s", &e.max_age_s, 1e-3, 5.0, "s", "Older than this behind the newest sample: event_late");
  s.add_double("sensed_events.max_lead_s", &e.max_lead_s, 0.0, 1.0, "s",
               "Stamped further ahead of the newest sample: event_implausible");
  s.add_double("sensed_events.duplicate_s", &e.duplicate_s, 0.0, 0.5, "s", "Same leg and kind closer than this: event_duplicate");
  s.add_double("sensed_events.min_interval", &e.min_interval, 0.0, 0.999, "cycles",
               "Same leg and kind sooner than this after the last: event_implausible (G8)");
  s.add_double("sensed_events.gate_sigmas", &e.gate_sigmas, 1e-3, 100.0, "std", "Innovation gate (G8): beyond it event_inconsistent");
  s.add_double("sensed_events.gate_min_cycles", &e.gate_min_cycles, 0.0, 0.5, "cycles", "The gate is never tighter than this (G8)");
  s.add_double("sensed_events.sensor_sd_s", &e.sensor_sd_s, 0.0, 0.05, "s",
               "The sensor's own timing precision (sd), removed from the model's forecast spread (G13)");
  s.add_double("sensed_events.stride_cv", &e.stride_cv, 1e-3, 1.0, "", "Stride-to-stride variation of v behind the event-interval measurement (G8)");
  s.add_double("sensed_events.timing_rate", &e.timing_rate, 0.0, 1.0, "", "Weight of each event in the subject's timing offset (G9)");
  s.add_double("sensed_events.timing_max_cycles", &e.timing_max_cycles, 0.0, 0.3, "cycles", "Bound of the timing offsets (G9)");
  runtime::StringRule kind;
  kind.choices = {"IC", "FF", "HO", "TO"};
  s.add_string_list("sensed_events.kinds", &c.sensed_kinds, kEvents, kind,
                    "Kinds the foot sensors report (an insole: IC,FF,HO,TO), known before their first report (G16); "
                    "kinds reported are added on their own");
}

void validate(EstimatorServiceConfig& c) {
  if (c.model.empty()) throw runtime::ConfigError("config key 'estimator.model' is required (a model file from `gaitcast train`)");
  if (!c.shard_subjects.empty() && !c.shard_pattern.empty()) {
    throw runtime::ConfigError("config keys 'shard.subjects' and 'shard.pattern' are exclusive: set one");
  }
  for (char ch : c.shard_pattern) {
    if (ch == '\'') throw runtime::ConfigError("config key 'shard.pattern' must not contain quotes");
  }
  c.mhe.formulation = parse_formulation(c.mhe_formulation);
  c.mhe.sensed.reports = {};
  for (const std::string& k : c.sensed_kinds) c.mhe.sensed.reports[static_cast<std::size_t>(*parse_event(k))] = true;  // choices checked it
  c.mhe.sample_time_s = 1.0 / c.rate_hz;
  try {
    gaitcast::validate(c.mhe);
  } catch (const std::invalid_argument& e) {
    throw runtime::ConfigError(std::string("config keys 'mhe.*' / 'estimator.rate_hz': ") + e.what());
  }
}

std::string shard_filter(const EstimatorServiceConfig& c) {
  if (!c.shard_pattern.empty()) return "subject_id LIKE '" + c.shard_pattern + "'";
  std::string expr;
  // Literals rather than %n parameters: Fast DDS allows at most 100 parameters. Ids hold no
  // quotes (checked when loaded).
  for (const auto& id : c.shard_subjects) expr += (expr.empty() ? "" : " OR ") + std::string("subject_id = '") + id + "'";
  return expr;
}

}  // namespace gaitcast::estimator

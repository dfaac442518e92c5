#include "validation/trial_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "data/causal_differentiator.hpp"
#include "validation/scoring.hpp"

namespace gaitcast::validation {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kKneeL = channel(Leg::Left, Joint::Knee);

void record_snapshot(const TrialTruth& truth, const Predictor& pred, const GaitEstimate& e, int trial_index,
                     int points, std::vector<SnapshotPoint>& out) {
  Vector6 q_now;
  for (int c = 0; c < kChannels; ++c) q_now(c) = truth.raw_angle(c, e.t_s);
  HorizonPrediction hp;
  for (int i = 0; i < points; ++i) {
    const double h = e.stride_time_s() * i / std::max(1, points - 1);
    pred.predict(e, q_now, h, hp);
    SnapshotPoint p;
    p.trial = trial_index;
    p.t_pred_s = e.t_s;
    p.t_target_s = e.t_s + h;
    p.predicted = hp.channel[kKneeL].velocity.value;
    p.std = hp.channel[kKneeL].velocity.std;
    p.measured = p.t_target_s <= truth.t_end() ? truth.measured(Signal::Velocity, kKneeL, p.t_target_s) : kNaN;
    out.push_back(p);
  }
}

}  // namespace

const char* to_string(InputMode m) { return m == InputMode::Causal ? "causal" : "zero-lag"; }

InputMode parse_input_mode(const std::string& text) {
  if (text == "causal") return InputMode::Causal;
  if (text == "zero-lag") return InputMode::ZeroLag;
  throw std::invalid_argument("input = '" + text + "' is invalid (allowed: causal, zero-lag)");
}

TrialRun run_trial(const TrialTruth& truth, int trial_index, const std::shared_ptr<const GaitModel>& model,
                   const TrialRunConfig& cfg) {
  const Trial& trial = truth.trial();
  EstimatorConfig est_cfg = cfg.estimator;
  // G16: as a deployment configures its sensor (sensed_events.kinds), the simulated one's kinds are known.
  for (GaitEvent e : cfg.event_sensor.events) est_cfg.sensed.reports[static_cast<std::size_t>(e)] = true;
  GaitEstimator est(model, est_cfg);
  const Predictor pred(*model, cfg.predictor);
  TrialRun out;
  ModelRun& run = out.run;
  out.warmup_end_s = truth.warmup_end_s(model->stats().stride_time_mean_s);
  const double calibration_end_s = cfg.calibration_walk_s > 0.0 ? trial.time_s(0) + cfg.calibration_walk_s : -HUGE_VAL;

  std::optional<CausalDifferentiator6> diff;
  if (cfg.input == InputMode::Causal) diff.emplace(trial.rate_hz, cfg.diff_cutoff_hz);
  out.input_delay_s = diff ? diff->group_delay_s() : 0.0;
  const Kinematics& kin = truth.kinematics();

  std::vector<EventSnapshot> snaps;
  snaps.reserve(static_cast<std::size_t>(trial.samples()));
  run.step_us.reserve(static_cast<std::size_t>(trial.samples()));
  run.step_us_tracking.reserve(static_cast<std::size_t>(trial.samples()));
  double next_snapshot = -HUGE_VAL;
  bool ever_locked = false;
  double pos[kChannels], vel[kChannels];
  const std::vector<SensedEvent> sensed =
      simulate_event_sensor(trial.events, trial.time_s(0), trial.time_s(trial.samples() - 1), cfg.event_sensor,
                            static_cast<std::uint64_t>(trial_index));
  std::size_t next_sensed = 0;
  run.sensed_events["reported"] += static_cast<std::int64_t>(sensed.size());
  for (const SensedEvent& s : sensed) run.sensed_events["reported_false"] += s.spurious ? 1 : 0;

  for (Eigen::Index i = 0; i < trial.samples(); ++i) {
    VelocitySample smp;
    if (cfg.input == InputMode::Causal) {
      for (int c = 0; c < kChannels; ++c) pos[c] = trial.angles_rad(i, c);
      diff->step(pos, vel);
      if (i == 0) {  // the first sample only initializes the backward difference
        ++run.excluded["samples_differentiator_start"];
        continue;
      }
      for (int c = 0; c < kChannels; ++c) smp.z(c) = vel[c];
    } else {
      smp.z = kin.velocity.row(i).transpose();
    }
    smp.t_s = trial.time_s(i) - out.input_delay_s;
    for (; next_sensed < sensed.size() && sensed[next_sensed].arrival_s <= trial.time_s(i); ++next_sensed) {
      const EventMark& m = sensed[next_sensed].mark;
      ++run.sensed_events[to_string(est.observe_event({m.time_s, m.leg, m.event}))];
    }

    const bool was_tracking = est.estimate().locked();
    const auto t_a = std::chrono::steady_clock::now();
    const SampleVerdict verdict = est.step(smp);
    const auto t_b = std::chrono::steady_clock::now();
    const float us = std::chrono::duration<float, std::micro>(t_b - t_a).count();
    run.step_us.push_back(us);
    if (was_tracking && est.estimate().locked() && !est.estimate().reinitialized) run.step_us_tracking.push_back(us);
    if (verdict != SampleVerdict::Accepted) {
      ++run.excluded[std::string("samples_rejected_") + to_string(verdict)];
      continue;
    }

    const GaitEstimate& e = est.estimate();
    if (e.t_s < calibration_end_s) {  // personalize: these samples adapted the model
      ++run.excluded["instants_in_calibration_walk"];
      continue;
    }
    const bool warm = e.t_s < out.warmup_end_s;
    const std::string prefix = warm ? "warmup_" : "";
    EventSnapshot snap;
    snap.t_s = e.t_s;
    snap.locked = e.locked();
    InstantRecord rec;
    InstantRecord* rp = cfg.record_instants ? &rec : nullptr;
    if (rp) {
      rec.trial = trial_index;
      rec.t_s = e.t_s;
      rec.mode = e.mode;
      rec.warmup = warm;
      rec.v = rec.s_l = rec.s_r = kNaN;
      rec.knee_meas_now = truth.measured(Signal::Velocity, kKneeL, e.t_s);
      for (int l = 0; l < kLegs; ++l) {
        rec.true_phase[l] = rec.ttic_std[l] = kNaN;
        rec.ttic_true[l] = truth.true_time_to_next_ic(static_cast<Leg>(l), e.t_s);
        for (int r = 0; r < kRules; ++r) rec.ttic_pred[r][l] = kNaN;
      }
      for (int h = 0; h < kHorizons; ++h) rec.knee_target[h] = rec.knee_pred[h] = rec.knee_std[h] = rec.knee_meas[h] = kNaN;
    }
    if (warm) ++run.excluded["instants_in_warmup"];
    if (!e.locked()) {
      ++run.excluded[prefix + "instants_not_locked_" + to_string(e.mode)];
    } else {
      ever_locked = true;
      MetricBlock& blk = warm ? run.warmup : run.main;
      ++blk.instants;
      Vector6 q_now;  // eq. (31)-(34) integration constant: the recorded angle at the estimate's time
      for (int c = 0; c < kChannels; ++c) q_now(c) = truth.raw_angle(c, e.t_s);
      KneeTrack knee;
      score_trajectory(truth, e.t_s, e.stride_time_s(),
                       [&](double h, HorizonPrediction& hp) { pred.predict(e, q_now, h, hp); }, blk, run.excluded,
                       prefix, &knee);
      score_phase(truth, e.t_s, e.phase_from_ic(Leg::Left), e.phase_from_ic(Leg::Right), blk, run.excluded, prefix, rp ? rec.true_phase : nullptr);
      snapshot_events(pred, e, snap);
      if (rp) {
        rec.v = e.v();
        rec.s_l = e.s_l();
        rec.s_r = e.s_r();
        for (int h = 0; h < kHorizons; ++h) {
          rec.knee_target[h] = knee.target[h];
          rec.knee_pred[h] = knee.pred[h];
          rec.knee_std[h] = knee.std[h];
          rec.knee_meas[h] = knee.meas[h];
        }
        for (int l = 0; l < kLegs; ++l) {
          for (int r = 0; r < kRules; ++r) rec.ttic_pred[r][l] = snap.at_s[r][l][0] - e.t_s;
          rec.ttic_std[l] = snap.std_s[static_cast<int>(cfg.predictor.rule)][l][0];
        }
      }
      if (cfg.record_snapshots && e.t_s >= next_snapshot) {
        record_snapshot(truth, pred, e, trial_index, cfg.snapshot_points, out.snapshots);
        next_snapshot = e.t_s + cfg.snapshot_every_s;
      }
    }
    snaps.push_back(snap);
    if (rp) out.instants.push_back(rec);
  }

  std::array<bool, kEvents> has{};
  for (GaitEvent ev : kAllEvents) has[static_cast<std::size_t>(ev)] = model->has_event(ev);
  std::vector<EventMark> scored;
  for (const EventMark& ev : trial.events) {
    if (ev.time_s - kEventLeadS >= calibration_end_s) {
      scored.push_back(ev);
    } else {
      ++run.excluded["events_in_calibration_walk"];
    }
  }
  score_events(scored, trial_index, has, snaps, out.warmup_end_s, run);
  if (const auto n = est.events_fused_at_lock_on()) run.sensed_events["fused_at_lock_on"] += static_cast<std::int64_t>(n);  // G17: of not_tracking
  for (Leg leg : {Leg::Left, Leg::Right})
    for (GaitEvent ev : kAllEvents) {
      const auto l = static_cast<std::size_t>(leg), k = static_cast<std::size_t>(ev);
      out.timing.events[l][k] = est.timing_events(leg, ev);
      out.timing.offset[l][k] = out.timing.events[l][k] > 0 ? est.estimate().event_phase_offset[l][k] : 0.0;
    }
  run.reinitializations = static_cast<std::int64_t>(est.estimate().reinitializations);
  run.trials_never_locked = ever_locked ? 0 : 1;
  return out;
}

}  // namespace gaitcast::validation

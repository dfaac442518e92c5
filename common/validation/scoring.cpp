#include "validation/scoring.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gaitcast::validation {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kKneeL = channel(Leg::Left, Joint::Knee);

/// Phase difference wrapped into [-0.5, 0.5) cycles.
double wrap_phase(double d) { return d - std::floor(d + 0.5); }
double frac(double s) { return s - std::floor(s); }
}  // namespace

void score_trajectory(const TrialTruth& truth, double t_s, double stride_s, const HorizonPredictFn& predict,
                      MetricBlock& blk, Excluded& excluded, const std::string& prefix, KneeTrack* knee) {
  HorizonPrediction hp;
  for (int h = 0; h < kHorizons; ++h) {
    if (knee) knee->target[h] = knee->pred[h] = knee->std[h] = knee->meas[h] = kNaN;
    const double horizon_s = kHorizonFractions[static_cast<std::size_t>(h)] * stride_s;
    const double target = t_s + horizon_s;
    if (target > truth.t_end()) {  // nothing measured there: excluded, counted
      ++excluded[prefix + "predictions_past_trial_end_h" + horizon_key(h)];
      continue;
    }
    predict(horizon_s, hp);
    for (int c = 0; c < kChannels; ++c) {
      const Joint joint = static_cast<Joint>(c % kJointsPerLeg);  // legs pooled per joint
      const JointPrediction& jp = hp.channel[static_cast<std::size_t>(c)];
      const SignalPrediction* sig[kSignals] = {&jp.angle, &jp.velocity, &jp.acceleration, &jp.jerk};
      for (Signal s : kAllSignals) {
        const SignalPrediction& p = *sig[static_cast<int>(s)];
        const double err = p.value - truth.measured(s, c, target);
        const double range = truth.range(s, c);
        if (range > 0.0) blk.trajectory.at(joint, s, h).add(100.0 * err / range);
        if (s == Signal::Angle) blk.angle_coverage.add(err, p.std);
        if (s == Signal::Velocity) blk.velocity_coverage.add(err, p.std);
      }
    }
    if (knee) {
      const SignalPrediction& kv = hp.channel[kKneeL].velocity;
      knee->target[h] = target;
      knee->pred[h] = kv.value;
      knee->std[h] = kv.std;
      knee->meas[h] = truth.measured(Signal::Velocity, kKneeL, target);
    }
  }
}

void score_phase(const TrialTruth& truth, double t_s, double s_l, double s_r, MetricBlock& blk, Excluded& excluded,
                 const std::string& prefix, double true_phase_out[kLegs]) {
  for (Leg leg : kAllLegs) {
    const double tp = truth.true_phase(leg, t_s);
    if (true_phase_out) true_phase_out[static_cast<int>(leg)] = tp;
    if (std::isnan(tp)) {
      ++excluded[prefix + "phase_outside_true_ic_span"];  // per leg and instant
      continue;
    }
    const double d = wrap_phase(frac(leg == Leg::Left ? s_l : s_r) - tp);
    blk.phase_sq_sum += d * d;
    ++blk.phase_n;
  }
}

void snapshot_events(const Predictor& pred, const GaitEstimate& e, EventSnapshot& snap) {
  EventPrediction ep;
  for (int r = 0; r < kRules; ++r) {
    pred.predict_events(e, static_cast<EventRule>(r), ep);
    for (int l = 0; l < kLegs; ++l)
      for (int k = 0; k < kEvents; ++k) {
        const EventTiming& et = ep.legs[static_cast<std::size_t>(l)][static_cast<std::size_t>(k)];
        snap.at_s[r][l][k] = et.available ? et.at_s : kNaN;
        snap.std_s[r][l][k] = et.available ? et.std_s : kNaN;
      }
  }
}

void score_events(const std::vector<EventMark>& events, int trial_index, const std::array<bool, kEvents>& model_has,
                  const std::vector<EventSnapshot>& snaps, double warmup_end_s, ModelRun& run) {
  for (const EventMark& ev : events) {
    if (!model_has[static_cast<std::size_t>(ev.event)]) {
      ++run.excluded[std::string("events_not_in_model_") + to_string(ev.event)];
      continue;
    }
    const double t_query = ev.time_s - kEventLeadS;
    const auto it = std::upper_bound(snaps.begin(), snaps.end(), t_query,
                                     [](double t, const EventSnapshot& s) { return t < s.t_s; });
    if (it == snaps.begin()) {
      ++run.excluded["events_before_first_estimate"];
      continue;
    }
    const EventSnapshot& s = *(it - 1);
    const bool warm = s.t_s < warmup_end_s;
    if (!s.locked) {
      ++run.excluded[warm ? "warmup_events_not_locked" : "events_not_locked"];
      continue;
    }
    if (warm) ++run.excluded["events_in_warmup"];
    MetricBlock& blk = warm ? run.warmup : run.main;
    const int l = static_cast<int>(ev.leg), k = static_cast<int>(ev.event);
    for (int r = 0; r < kRules; ++r) {
      EventError err;
      err.trial = trial_index;
      err.leg = ev.leg;
      err.event = ev.event;
      err.t_event_s = ev.time_s;
      err.t_query_s = s.t_s;
      err.predicted_s = s.at_s[r][l][k];
      err.std_s = s.std_s[r][l][k];
      blk.events[static_cast<std::size_t>(r)].push_back(err);
      blk.event_coverage[static_cast<std::size_t>(r)].add(err.predicted_s - err.t_event_s, err.std_s);
    }
  }
}

}  // namespace gaitcast::validation

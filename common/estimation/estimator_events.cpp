// Sensed gait events as measurements (paper §VI; docs/method.md G8, G9, G11, G13, G15, G16): screening,
// the innovation gate, the arrival-cost update, and the model's own forecasts checked against
// the events when they come.
#include <algorithm>
#include <cmath>
#include <limits>

#include "estimation/estimator.hpp"

namespace gaitcast {

std::uint64_t GaitEstimator::events_rejected() const {
  std::uint64_t n = 0;
  for (int v = 1; v < kEventVerdicts; ++v) n += sensed_.counted(static_cast<EventVerdict>(v));
  return n - sensed_.fused_at_lock_on();  // G17: held, then used
}

EventVerdict GaitEstimator::observe_event(const EventObservation& ev) {
  EventVerdict verdict = EventVerdict::Accepted;
  if (!std::isfinite(ev.t_s) || !std::isfinite(ev.confidence)) {
    verdict = EventVerdict::NonFinite;
  } else if (!model_->has_event(ev.event)) {
    verdict = EventVerdict::Unsupported;
  } else if (est_.mode != EstimatorMode::Tracking) {
    verdict = EventVerdict::NotTracking;
  } else {
    verdict = sensed_.screen(ev, last_t_, est_.v());
  }
  if (verdict == EventVerdict::Accepted) verdict = fuse_event(ev);
  if (verdict == EventVerdict::NotTracking) sensed_.hold(ev);  // G17: fused at lock-on if still explained
  // G16: whatever was made of it, a reported event happened; the predictor keeps it out of the past.
  if (verdict == EventVerdict::Accepted || verdict == EventVerdict::Inconsistent || verdict == EventVerdict::NotTracking) {
    sensed_.note_report(ev, have_last_ ? last_t_ : std::numeric_limits<double>::quiet_NaN());
  }
  sensed_.count(verdict);
  est_.sensed_events_used = sensed_.used();
  publish_sensed();
  return verdict;
}

void GaitEstimator::fuse_held_events() {
  // G17: the lock-on solved the start-up buffer, so its state explains the reports stamped inside
  // it: they are screened (as if current) and gated like any other; each stays counted NotTracking.
  const double t_first = init_buffer_.empty() ? est_.t_s : init_buffer_.front().t_s;
  for (const EventObservation& ev : sensed_.take_held()) {
    if (ev.t_s < t_first || ev.t_s > est_.t_s) continue;
    // FF and HO differ between labs (G15): one used now would reset G15's run of refusals.
    if (ev.event != GaitEvent::IC && ev.event != GaitEvent::TO) continue;
    if (sensed_.screen(ev, ev.t_s, est_.v()) == EventVerdict::Accepted && fuse_event(ev) == EventVerdict::Accepted) {
      sensed_.count_fused_at_lock_on();
    }
  }
  est_.sensed_events_used = sensed_.used();
  publish_sensed();
}

void GaitEstimator::publish_sensed() {
  std::array<double, kEvents> model_phase{};
  for (GaitEvent e : kAllEvents) model_phase[static_cast<std::size_t>(e)] = model_->has_event(e) ? model_->mean_event_phase(e) : 0.0;
  est_.event_phase_offset = sensed_.offsets(model_phase);
  for (Leg leg : {Leg::Left, Leg::Right}) est_.sensed_timing[static_cast<std::size_t>(leg)] = sensed_.timing(leg);
}

void GaitEstimator::note_forecasts() {
  if (sensed_.used() == 0 || est_.mode != EstimatorMode::Tracking) return;
  // G13: the model's own time to each sensed kind (eq. 35-36 with the G9 offsets, grace rule),
  // remembered near kForecastLeadS ahead and compared with the event when it is sensed.
  const int m = model_->modes();
  const auto xstar = est_.x.segment(kIdxLatent, m);
  const double v = est_.v();
  for (Leg leg : {Leg::Left, Leg::Right}) {
    const double s = leg == Leg::Left ? est_.s_l() : est_.s_r();
    for (GaitEvent ev : kAllEvents) {
      if (!sensed_.has_sensed(leg, ev) || !model_->has_event(ev)) continue;
      const double s_ev = model_->event_phase(ev, xstar) + est_.event_phase_offset[static_cast<std::size_t>(leg)][static_cast<std::size_t>(ev)];
      double dphase = s_ev - (s - std::floor(s));
      dphase -= std::floor(dphase + 0.1);  // [-0.1, 0.9): the predictor's grace rule
      sensed_.note_forecast(leg, ev, est_.t_s, dphase / v);
    }
  }
}

EventVerdict GaitEstimator::fuse_event(const EventObservation& ev) {
  // y = s_leg(t_e) - H_ev x* = b_ev + offset + k, with s_leg(t_e) = s_l(t) + v (t_e - t) - [ds].
  const int m = model_->modes();
  auto row_at = [&](double t_ref) {
    Eigen::RowVectorXd a = Eigen::RowVectorXd::Zero(n_);
    a(kIdxV) = ev.t_s - t_ref;
    a(kIdxSl) = 1.0;
    if (ev.leg == Leg::Right) a(kIdxDs) = -1.0;
    if (m > 0) a.segment(kIdxLatent, m) = -model_->event_phase_gradient(ev.event);
    return a;
  };
  const double base = model_->mean_event_phase(ev.event) + sensed_.offset(ev.leg, ev.event);
  // r over the NIS baseline: the prior is that much too confident on this subject (G8).
  const double r = (cfg_.event_sigma * cfg_.event_sigma + model_->event_noise_variance(ev.event)) / ev.confidence /
                   std::max(1.0, est_.variance_scale);
  // G8: gate on the current estimate, which has seen every sample so far.
  const Eigen::RowVectorXd a_now = row_at(est_.t_s);
  const double predicted_now = a_now.dot(est_.x);
  const double k = std::round(predicted_now - base);  // which cycle's event this is
  const double innovation = base + k - predicted_now;
  const double s = (a_now * est_.P * a_now.transpose())(0, 0) * std::max(1.0, est_.variance_scale) + r;
  // G9's residual: where the sensed event falls in the model's phase.
  double residual = predicted_now - model_->mean_event_phase(ev.event);
  residual -= std::round(residual);
  if (std::abs(innovation) > std::max(cfg_.sensed.gate_min_cycles, cfg_.sensed.gate_sigmas * std::sqrt(s))) {
    // G15: refused events that keep agreeing are this sensor's definition of the kind.
    sensed_.refuse(ev, residual);
    return EventVerdict::Inconsistent;
  }
  if (sensed_.redefined(ev.leg, ev.event)) {
    // G15: the model's H_ev describes the training lab's event, not this one: it times the
    // kind's forecasts (G9, G11, G13) but is not a measurement of the state.
    sensed_.accept(ev, residual, est_.v());
    return EventVerdict::Accepted;
  }
  const Eigen::RowVectorXd a = row_at(arrival_.time());
  arrival_.absorb_scalar(a, base + k - a.dot(arrival_.mean()), r);
  // Stride frequency from consecutive sensed events of one kind and leg (G8): 1 / interval.
  const double t_prev = sensed_.last_time(ev.leg, ev.event);
  if (std::isfinite(t_prev) && ev.t_s - t_prev > 0.5 / est_.v() && ev.t_s - t_prev < 1.5 / est_.v()) {
    Eigen::RowVectorXd av = Eigen::RowVectorXd::Zero(n_);
    av(kIdxV) = 1.0;
    const double v_obs = 1.0 / (ev.t_s - t_prev);
    const double rv = std::pow(cfg_.sensed.stride_cv * v_obs, 2) / std::max(1.0, est_.variance_scale);
    arrival_.absorb_scalar(av, v_obs - arrival_.mean()(kIdxV), rv);
  }
  sensed_.accept(ev, residual, est_.v());
  return EventVerdict::Accepted;
}

}  // namespace gaitcast

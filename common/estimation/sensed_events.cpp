#include "estimation/sensed_events.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace gaitcast {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A phase difference wrapped into [-0.5, 0.5) cycles.
double wrap_cycle(double d) { return d - std::floor(d + 0.5); }

void require(bool ok, const char* key, double value, const char* range) {
  if (!ok) throw std::invalid_argument(std::string("sensed_events.") + key + " = " + std::to_string(value) +
                                       " is invalid (allowed: " + range + ")");
}
}  // namespace

const char* to_string(EventVerdict v) {
  switch (v) {
    case EventVerdict::Accepted: return "accepted";
    case EventVerdict::NotTracking: return "not_tracking";
    case EventVerdict::Unsupported: return "unsupported";
    case EventVerdict::NonFinite: return "non_finite";
    case EventVerdict::Late: return "late";
    case EventVerdict::Duplicate: return "duplicate";
    case EventVerdict::OutOfOrder: return "out_of_order";
    case EventVerdict::Implausible: return "implausible";
    case EventVerdict::Inconsistent: return "inconsistent";
  }
  return "unknown";
}

void validate(const SensedEventConfig& c) {
  require(c.max_age_s > 0.0 && c.max_age_s <= 5.0, "max_age_s", c.max_age_s, "(0, 5]");
  require(c.max_lead_s >= 0.0 && c.max_lead_s <= 1.0, "max_lead_s", c.max_lead_s, "[0, 1]");
  require(c.duplicate_s >= 0.0 && c.duplicate_s <= 0.5, "duplicate_s", c.duplicate_s, "[0, 0.5]");
  require(c.min_interval >= 0.0 && c.min_interval < 1.0, "min_interval", c.min_interval, "[0, 1)");
  require(c.gate_sigmas > 0.0 && c.gate_sigmas <= 100.0, "gate_sigmas", c.gate_sigmas, "(0, 100]");
  require(c.gate_min_cycles >= 0.0 && c.gate_min_cycles <= 0.5, "gate_min_cycles", c.gate_min_cycles, "[0, 0.5]");
  require(c.stride_cv > 0.0 && c.stride_cv <= 1.0, "stride_cv", c.stride_cv, "(0, 1]");
  require(c.timing_rate >= 0.0 && c.timing_rate <= 1.0, "timing_rate", c.timing_rate, "[0, 1]");
  require(c.timing_max_cycles >= 0.0 && c.timing_max_cycles <= 0.3, "timing_max_cycles", c.timing_max_cycles,
          "[0, 0.3]");
  require(c.sensor_sd_s >= 0.0 && c.sensor_sd_s <= 0.05, "sensor_sd_s", c.sensor_sd_s, "[0, 0.05]");
}

EventVerdict SensedEventTracker::screen(const EventObservation& ev, double newest_t_s, double v) const {
  if (!std::isfinite(ev.t_s) || !std::isfinite(ev.confidence)) return EventVerdict::NonFinite;
  if (!(ev.confidence > 0.0 && ev.confidence <= 1.0)) return EventVerdict::Implausible;
  if (ev.t_s < newest_t_s - cfg_.max_age_s) return EventVerdict::Late;
  if (ev.t_s > newest_t_s + cfg_.max_lead_s) return EventVerdict::Implausible;
  const double last = last_t_[static_cast<std::size_t>(ev.leg)][static_cast<std::size_t>(ev.event)];
  if (std::isnan(last)) return EventVerdict::Accepted;
  if (std::abs(ev.t_s - last) <= cfg_.duplicate_s) return EventVerdict::Duplicate;
  if (ev.t_s < last) return EventVerdict::OutOfOrder;
  // G8: one event of a kind per stride; a second one within min_interval of a cycle is false.
  if ((ev.t_s - last) * v < cfg_.min_interval) return EventVerdict::Implausible;
  return EventVerdict::Accepted;
}

void SensedEventTracker::accept(const EventObservation& ev, double residual, double v) {
  const auto leg = static_cast<std::size_t>(ev.leg), kind = static_cast<std::size_t>(ev.event);
  // G11: a stride duration from consecutive sensed ICs (screen() already refused ones too close).
  const double interval = ev.t_s - last_t_[leg][kind];
  if (ev.event == GaitEvent::IC && !std::isnan(interval) && interval < 5.0 &&
      (v <= 0.0 || (interval * v > 0.6 && interval * v < 1.5))) {
    auto& ring = interval_[leg];
    if (intervals_[leg] == kIntervals) std::rotate(ring.begin(), ring.begin() + 1, ring.end());
    else ++intervals_[leg];
    ring[static_cast<std::size_t>(intervals_[leg] - 1)] = interval;
  }
  last_t_[leg][kind] = ev.t_s;
  // G13: score the model's forecast of this event, if one was made near the lead.
  Forecast& f = forecast_[leg][kind];
  if (std::isfinite(f.at_s) && std::abs(f.at_s - ev.t_s) < 0.5) {
    ForecastErrors& e = forecast_err_[leg][kind];
    const double err = f.at_s - ev.t_s;
    const double rate = std::max(cfg_.timing_rate, 1.0 / static_cast<double>(++e.n));
    e.mean += rate * (err - e.mean);
    e.mean_sq += rate * (err * err - e.mean_sq);
  }
  f = Forecast{};
  // G9: a slow average of where this subject's sensed event falls in the model's phase; the
  // stride-to-stride part stays in the estimator's phase through the measurement itself.
  // A running mean over the first events (1/k), then the slow average: short walks learn it too.
  double& off = offset_[leg][kind];
  const double rate = std::max(cfg_.timing_rate, 1.0 / static_cast<double>(++offset_events_[leg][kind]));
  const double centre = definition_[leg][kind];
  off += rate * ev.confidence * (wrap_cycle(residual - centre) - (off - centre));
  off = std::clamp(off, centre - cfg_.timing_max_cycles, centre + cfg_.timing_max_cycles);
  refused_n_[kind] = 0;
}

void SensedEventTracker::note_report(const EventObservation& ev, double newest_t_s) {
  if (!std::isfinite(ev.t_s)) return;
  if (std::isfinite(newest_t_s) && (ev.t_s < newest_t_s - cfg_.max_age_s || ev.t_s > newest_t_s + cfg_.max_lead_s)) return;
  double& last = reported_t_[static_cast<std::size_t>(ev.leg)][static_cast<std::size_t>(ev.event)];
  if (std::isfinite(last) && ev.t_s <= last) return;
  last = ev.t_s;
  reports_[static_cast<std::size_t>(ev.event)] = true;
}

bool SensedEventTracker::refuse(const EventObservation& ev, double residual) {
  // G15: IC is the phase origin and TO the load's end; only FF/HO differ in definition by lab.
  if (ev.event != GaitEvent::FF && ev.event != GaitEvent::HO) return false;
  const auto kind = static_cast<std::size_t>(ev.event);
  auto& ring = refused_[kind];
  int& n = refused_n_[kind];
  if (n == kDefinitionEvents) std::rotate(ring.begin(), ring.begin() + 1, ring.end());
  else ++n;
  ring[static_cast<std::size_t>(n - 1)] = residual;
  if (n < kDefinitionEvents) return false;
  // G15: a circular mean around the newest; all must lie within half the gate's floor of it (false
  // events fall anywhere in the stride, a different definition of the event at one place).
  double mean = 0.0;
  for (double r : ring) mean += wrap_cycle(r - residual) / kDefinitionEvents;
  for (double r : ring)
    if (std::abs(wrap_cycle(r - residual) - mean) > 0.5 * cfg_.gate_min_cycles) return false;
  const double centre = wrap_cycle(residual + mean);
  for (std::size_t l = 0; l < definition_.size(); ++l) {
    definition_[l][kind] = centre;
    redefined_[l][kind] = true;
    offset_[l][kind] = centre;
    offset_events_[l][kind] = std::max(offset_events_[l][kind], kDefinitionEvents);
  }
  n = 0;
  return true;
}

SensedEventTracker::Offsets SensedEventTracker::offsets(const std::array<double, kEvents>& model_phase) const {
  Offsets out = offset_;
  constexpr auto kIC = static_cast<std::size_t>(GaitEvent::IC), kTO = static_cast<std::size_t>(GaitEvent::TO);
  const double s_to = model_phase[kTO];
  for (std::size_t leg = 0; leg < out.size(); ++leg) {
    if (offset_events_[leg][kIC] == 0 || offset_events_[leg][kTO] == 0 || !(s_to > 0.0)) continue;
    for (GaitEvent ev : {GaitEvent::FF, GaitEvent::HO}) {
      const auto k = static_cast<std::size_t>(ev);
      if (offset_events_[leg][k] > 0) continue;  // sensed itself
      // G9: stance stretched between the sensed IC and TO; the event keeps its share of it.
      const double share = std::clamp(model_phase[k] / s_to, 0.0, 1.0);
      out[leg][k] = offset_[leg][kIC] + share * (offset_[leg][kTO] - offset_[leg][kIC]);
    }
  }
  return out;
}

double SensedEventTracker::offset(Leg leg, GaitEvent ev) const {
  return offset_[static_cast<std::size_t>(leg)][static_cast<std::size_t>(ev)];
}

void SensedEventTracker::set_prior(const Offsets& offset, const std::array<std::array<int, kEvents>, kLegs>& events) {
  prior_offset_ = offset;
  prior_events_ = events;
  reset();
}

void SensedEventTracker::reset() {
  restart();
  offset_ = prior_offset_;
  definition_ = prior_offset_;  // G9's bound about the person's own timing (G42)
  for (auto& leg : redefined_) leg.fill(false);
  offset_events_ = prior_events_;
  for (auto& leg : forecast_err_) leg.fill(ForecastErrors{});
  counts_.fill(0);
  fused_at_lock_on_ = 0;
  reports_ = cfg_.reports;
}

void SensedEventTracker::hold(const EventObservation& ev) {
  if (held_n_ == kHeld) std::rotate(held_.begin(), held_.begin() + 1, held_.end());
  else ++held_n_;
  held_[held_n_ - 1] = ev;
}

SensedEventTracker::HeldReports SensedEventTracker::take_held() {
  HeldReports out{held_, held_n_};
  held_n_ = 0;
  return out;
}

void SensedEventTracker::restart() {
  held_n_ = 0;
  for (auto& leg : last_t_) leg.fill(kNaN);
  for (auto& leg : reported_t_) leg.fill(kNaN);
  for (auto& leg : forecast_) leg.fill(Forecast{});
  refused_n_.fill(0);
  intervals_.fill(0);
}

void SensedEventTracker::note_forecast(Leg leg, GaitEvent ev, double t_s, double time_to_s) {
  if (!(time_to_s > 0.5 * kForecastLeadS && time_to_s < 1.5 * kForecastLeadS)) return;
  Forecast& f = forecast_[static_cast<std::size_t>(leg)][static_cast<std::size_t>(ev)];
  const double at = t_s + time_to_s;
  // A forecast of another event (more than half the lead away) replaces it; of the same
  // event, the one nearest the lead is kept.
  if (!std::isfinite(f.at_s) || std::abs(at - f.at_s) > 0.5 * kForecastLeadS ||
      std::abs(time_to_s - kForecastLeadS) < std::abs(f.lead_s - kForecastLeadS)) {
    f.at_s = at;
    f.lead_s = time_to_s;
  }
}

SensedTiming SensedEventTracker::timing(Leg leg) const {
  SensedTiming t;
  const auto l = static_cast<std::size_t>(leg);
  t.last_s = last_t_[l];
  t.reported_s = reported_t_[l];
  t.reports = reports_;
  for (std::size_t k = 0; k < t.forecast_bias_s.size(); ++k) {
    const ForecastErrors& e = forecast_err_[l][k];
    if (e.n < kForecastMinErrors) continue;
    const double sd = std::sqrt(std::max(0.0, e.mean_sq - e.mean * e.mean));
    // G13 shrinkage: the mean of n_eff errors is uncertain by sd^2 / n_eff; a bias within that
    // (a model that already fits, a jittery sensor) is mostly noise and is pulled toward 0.
    const double n_eff = std::min(static_cast<double>(e.n), (2.0 - cfg_.timing_rate) / cfg_.timing_rate);
    const double b2 = e.mean * e.mean, se2 = sd * sd / n_eff;
    t.forecast_bias_s[k] = b2 + se2 > 0.0 ? e.mean * b2 / (b2 + se2) : 0.0;
    // G13: the sensed stamp's own noise is in every error, not in the model's forecast.
    t.forecast_sd_s[k] = std::sqrt(std::max(0.0, sd * sd - cfg_.sensor_sd_s * cfg_.sensor_sd_s));
  }
  const int n = intervals_[l];
  if (n == 0) return t;
  const auto& ring = interval_[l];
  const int recent = std::min(n, 3);
  double sum = 0.0;
  for (int i = n - recent; i < n; ++i) sum += ring[static_cast<std::size_t>(i)];
  t.stride_s = sum / recent;
  double mean = 0.0, sq = 0.0;
  for (int i = 0; i < n; ++i) mean += ring[static_cast<std::size_t>(i)] / n;
  for (int i = 0; i < n; ++i) sq += std::pow(ring[static_cast<std::size_t>(i)] - mean, 2);
  // Until three intervals are known, assume the typical 3 % stride-to-stride variation; never
  // below 1 % (a treadmill at constant speed still varies that much).
  // G11a: the next interval's predictive spread, not the intervals' own: the mean of `recent`
  // is itself uncertain (x sqrt(1 + 1/recent)) and a spread from n intervals is a Student-t's
  // (its 97.5 % quantile over the normal's 1.96), so 1.96 stride_std_s holds 95 %.
  static constexpr std::array<double, kIntervals + 1> kT975{0.0, 0.0, 0.0, 4.303, 3.182, 2.776};  // by n: n - 1 dof
  const double spread = n >= 3 ? std::sqrt(sq / (n - 1)) * std::sqrt(1.0 + 1.0 / recent) * kT975[static_cast<std::size_t>(n)] / 1.96
                               : 0.03 * t.stride_s;
  t.stride_std_s = std::max(spread, 0.01 * t.stride_s);
  return t;
}

}  // namespace gaitcast

#include "gait/sensed_events.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace gaitcast {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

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

void SensedEventTracker::accept(const EventObservation& ev, double residual) {
  const auto leg = static_cast<std::size_t>(ev.leg), kind = static_cast<std::size_t>(ev.event);
  // G11: a stride duration from consecutive sensed ICs (screen() already refused ones too close).
  if (ev.event == GaitEvent::IC && !std::isnan(last_t_[leg][kind]) && ev.t_s - last_t_[leg][kind] < 5.0) {
    auto& ring = interval_[leg];
    if (intervals_[leg] == kIntervals) std::rotate(ring.begin(), ring.begin() + 1, ring.end());
    else ++intervals_[leg];
    ring[static_cast<std::size_t>(intervals_[leg] - 1)] = ev.t_s - last_t_[leg][kind];
  }
  last_t_[leg][kind] = ev.t_s;
  // G9: a slow average of where this subject's sensed event falls in the model's phase; the
  // stride-to-stride part stays in the estimator's phase through the measurement itself.
  // A running mean over the first events (1/k), then the slow average: short walks learn it too.
  double& off = offset_[leg][kind];
  const double rate = std::max(cfg_.timing_rate, 1.0 / static_cast<double>(++offset_events_[leg][kind]));
  off += rate * ev.confidence * (residual - off);
  off = std::clamp(off, -cfg_.timing_max_cycles, cfg_.timing_max_cycles);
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

void SensedEventTracker::reset() {
  restart();
  for (auto& leg : offset_) leg.fill(0.0);
  for (auto& leg : offset_events_) leg.fill(0);
  counts_.fill(0);
}

void SensedEventTracker::restart() {
  for (auto& leg : last_t_) leg.fill(kNaN);
  intervals_.fill(0);
}

SensedTiming SensedEventTracker::timing(Leg leg) const {
  SensedTiming t;
  const auto l = static_cast<std::size_t>(leg);
  t.last_s = last_t_[l];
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
  const double spread = n >= 3 ? std::sqrt(sq / (n - 1)) : 0.03 * t.stride_s;
  t.stride_std_s = std::max(spread, 0.01 * t.stride_s);
  return t;
}

}  // namespace gaitcast

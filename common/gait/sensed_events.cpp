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
  last_t_[leg][kind] = ev.t_s;
  // G9: a slow average of where this subject's sensed event falls in the model's phase; the
  // stride-to-stride part stays in the estimator's phase through the measurement itself.
  double& off = offset_[leg][kind];
  off += cfg_.timing_rate * ev.confidence * (residual - off);
  off = std::clamp(off, -cfg_.timing_max_cycles, cfg_.timing_max_cycles);
}

double SensedEventTracker::offset(Leg leg, GaitEvent ev) const {
  return offset_[static_cast<std::size_t>(leg)][static_cast<std::size_t>(ev)];
}

void SensedEventTracker::reset() {
  restart();
  for (auto& leg : offset_) leg.fill(0.0);
  counts_.fill(0);
}

void SensedEventTracker::restart() {
  for (auto& leg : last_t_) leg.fill(kNaN);
}

}  // namespace gaitcast

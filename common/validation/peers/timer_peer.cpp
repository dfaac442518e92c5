#include "validation/peers/timer_peer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace gaitcast::validation {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

void validate(const TimerConfig& cfg) {
  if (cfg.strides_mean < 1 || cfg.strides_mean > 20)
    throw std::invalid_argument("timer: strides_mean = " + std::to_string(cfg.strides_mean) + " is invalid (allowed: 1..20)");
  if (cfg.min_strides < 1 || cfg.min_strides > 20)
    throw std::invalid_argument("timer: min_strides = " + std::to_string(cfg.min_strides) + " is invalid (allowed: 1..20)");
  if (!std::isfinite(cfg.ic_offset_s) || std::abs(cfg.ic_offset_s) > 2.0)
    throw std::invalid_argument("timer: ic_offset_s = " + std::to_string(cfg.ic_offset_s) + " is invalid (allowed: [-2, 2])");
  if (!(cfg.detector.hysteresis_rad > 0.0) || !(cfg.detector.min_interval_s >= 0.0))
    throw std::invalid_argument("timer: detector hysteresis_rad must be > 0 and min_interval_s >= 0");
  for (GaitEvent ev : kModelledEvents) {
    const double s = cfg.mean_event_phase[static_cast<std::size_t>(ev)];
    if (!(s > 0.0 && s < 1.0))
      throw std::invalid_argument(std::string("timer: mean_event_phase[") + to_string(ev) + "] = " + std::to_string(s) +
                                  " is invalid (allowed: (0, 1))");
  }
}

TimerPeer::TimerPeer(const TimerConfig& cfg) : cfg_(cfg) {
  validate(cfg_);
  for (LegState& s : legs_) {
    s.last.fill(kNaN);
    s.detector = HipPeakDetector(cfg_.detector);
  }
}

void TimerPeer::add_ic(LegState& s, double t_ic) {
  if (!s.ic.empty() && !(t_ic > s.ic.back())) {  // out of order or duplicate: counted, not used
    ++rejected_;
    return;
  }
  if (!s.ic.empty()) ++s.strides;
  s.ic.push_back(t_ic);
  while (static_cast<int>(s.ic.size()) > cfg_.strides_mean + 1) s.ic.pop_front();
}

void TimerPeer::on_sample(double t_s, const Vector6& angles_rad) {
  if (cfg_.sensed[static_cast<std::size_t>(GaitEvent::IC)]) return;  // ICs come from the sensor
  for (Leg leg : kAllLegs) {
    LegState& s = legs_[static_cast<std::size_t>(leg)];
    double t_peak = 0.0;
    const double hip = angles_rad(channel(leg, Joint::Hip));
    if (std::isfinite(hip) && s.detector.step(t_s, hip, t_peak)) {
      s.pending_ic_s = t_peak + cfg_.ic_offset_s;  // G21: IC = hip flexion peak + learned offset
      s.pending = true;
    }
    // An IC estimate becomes the "last IC" once its time is reached (it may lie ahead of the
    // detection when the learned offset exceeds the detection delay).
    if (s.pending && s.pending_ic_s <= t_s) {
      s.pending = false;
      add_ic(s, s.pending_ic_s);
    }
  }
}

void TimerPeer::on_sensed_event(const EventObservation& ev) {
  const auto k = static_cast<std::size_t>(ev.event);
  if (!std::isfinite(ev.t_s) || !cfg_.sensed[k]) {
    ++rejected_;
    return;
  }
  LegState& s = legs_[static_cast<std::size_t>(ev.leg)];
  if (ev.event == GaitEvent::IC) {
    add_ic(s, ev.t_s);
    return;
  }
  if (std::isfinite(s.last[k]) && !(ev.t_s > s.last[k])) {
    ++rejected_;
    return;
  }
  s.last[k] = ev.t_s;
}

double TimerPeer::mean_stride_s(Leg leg) const {
  const LegState& s = legs_[static_cast<std::size_t>(leg)];
  if (s.ic.size() < 2) return kNaN;
  return (s.ic.back() - s.ic.front()) / static_cast<double>(s.ic.size() - 1);  // mean of the last strides
}

bool TimerPeer::predict(double t_s, PeerPrediction& out) const {
  for (const LegState& s : legs_)
    if (s.strides < cfg_.min_strides) return false;
  for (Leg leg : kAllLegs) {
    const auto l = static_cast<std::size_t>(leg);
    const LegState& s = legs_[l];
    const double T = mean_stride_s(leg), t_ic = s.ic.back();
    out.phase[l] = std::clamp((t_s - t_ic) / T, 0.0, std::nextafter(1.0, 0.0));
    for (GaitEvent ev : kAllEvents) {
      const auto k = static_cast<std::size_t>(ev);
      // A sensed event times itself; an unsensed one follows the last IC at the mean timing.
      const bool own = ev != GaitEvent::IC && std::isfinite(s.last[k]);
      const double t_last = own ? s.last[k] : t_ic + (cfg_.mean_event_phase[k] - 1.0) * T;
      out.next_event_s[l][k] = next_occurrence_s(t_last, T, t_s, kPeerGrace);
    }
  }
  return true;
}

}  // namespace gaitcast::validation

#include "validation/trial_truth.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gaitcast::validation {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

TrialTruth::TrialTruth(const Trial& trial, const FilterConfig& filter)
    : trial_(&trial), kin_(compute_kinematics(trial, filter)) {
  t0_ = trial.time_s(0);
  t1_ = trial.time_s(trial.samples() - 1);
  for (const EventMark& e : trial.events)
    if (e.event == GaitEvent::IC) ic_[static_cast<std::size_t>(e.leg)].push_back(e.time_s);
  for (auto& v : ic_) std::sort(v.begin(), v.end());
  for (Signal s : kAllSignals) {
    const ChannelMatrix& m = signal(s);
    for (int c = 0; c < kChannels; ++c)
      range_[static_cast<std::size_t>(s)][static_cast<std::size_t>(c)] = m.col(c).maxCoeff() - m.col(c).minCoeff();
  }
}

int TrialTruth::strides() const {
  int n = 0;
  for (const auto& v : ic_) n += std::max(0, static_cast<int>(v.size()) - 1);
  return n;
}

double TrialTruth::warmup_end_s(double fallback_stride_s) const {
  double first_start = HUGE_VAL, duration = fallback_stride_s;
  for (const auto& v : ic_) {
    if (v.size() >= 2 && v[0] < first_start) {
      first_start = v[0];
      duration = v[1] - v[0];
    }
  }
  return t0_ + duration;
}

double TrialTruth::true_phase(Leg leg, double t) const {
  const auto& v = ic_[static_cast<std::size_t>(leg)];
  if (v.size() < 2 || t < v.front() || t > v.back()) return kNaN;
  const auto it = std::upper_bound(v.begin(), v.end(), t);
  const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(it - v.begin()), v.size() - 1);
  const double a = v[k - 1], b = v[k];
  const double s = (t - a) / (b - a);
  return s >= 1.0 ? 0.0 : s;
}

double TrialTruth::true_time_to_next_ic(Leg leg, double t) const {
  const auto& v = ic_[static_cast<std::size_t>(leg)];
  const auto it = std::upper_bound(v.begin(), v.end(), t);
  return it == v.end() ? kNaN : *it - t;
}

const ChannelMatrix& TrialTruth::signal(Signal s) const {
  switch (s) {
    case Signal::Angle: return kin_.angle_rad;
    case Signal::Velocity: return kin_.velocity;
    case Signal::Acceleration: return kin_.acceleration;
    case Signal::Jerk: return kin_.jerk;
  }
  return kin_.angle_rad;
}

double TrialTruth::interp(const ChannelMatrix& m, int channel, double t) const {
  const Eigen::Index n = m.rows();
  const double pos = std::clamp((t - t0_) * trial_->rate_hz, 0.0, static_cast<double>(n - 1));
  const auto i = std::min<Eigen::Index>(static_cast<Eigen::Index>(pos), n - 2);
  const double a = pos - static_cast<double>(i);
  return m(i, channel) * (1.0 - a) + m(i + 1, channel) * a;
}

double TrialTruth::measured(Signal s, int channel, double t) const { return interp(signal(s), channel, t); }

double TrialTruth::raw_angle(int channel, double t) const { return interp(trial_->angles_rad, channel, t); }

}  // namespace gaitcast::validation

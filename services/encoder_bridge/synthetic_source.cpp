#include "encoder_bridge/synthetic_source.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

namespace gaitcast::bridge {

Eigen::Index whole_strides_end(const Eigen::VectorXd& phase) {
  // The last sample i whose phase has passed one more whole stride since sample 0 than the
  // sample before it: sample i then sits at (almost) the same phase as sample 0.
  if (phase.size() < 2 || !std::isfinite(phase(0))) return phase.size();
  const double start = phase(0);
  for (Eigen::Index i = phase.size() - 1; i > 0; --i) {
    if (std::floor(phase(i) - start) > std::floor(phase(i - 1) - start)) return i;
  }
  return phase.size();  // shorter than one stride: loop as generated
}

SyntheticSource::SyntheticSource(const SynthSubject& subject, const SynthConfig& config,
                                 bool exact_velocity, bool loop)
    : loop_(loop) {
  SynthTrial st = synthesize_walk(subject, config);
  angles_ = std::move(st.trial.angles_rad);
  if (exact_velocity) {
    velocity_ = std::move(st.truth.velocity);
    for (Eigen::Index i = 0; i < velocity_.rows(); ++i) {
      if (st.truth.dropped[static_cast<std::size_t>(i)]) velocity_.row(i).setConstant(std::numeric_limits<double>::quiet_NaN());
    }
  }
  if (loop) {
    // Loop after a whole number of strides, so the gait phase runs on across the wrap. Cut
    // anywhere, the wrap was a phase jump that made every subject re-initialize at the same
    // instant (the soak's 120 s runs: 66 re-initializations of 20 subjects and states up to
    // 58 ms late at the wrap, against 12, all at start-up, in 60 s runs).
    const Eigen::VectorXd& phase = st.truth.phase_l;
    const Eigen::Index cut = whole_strides_end(phase);
    if (cut > 1) {
      angles_.conservativeResize(cut, Eigen::NoChange);
      if (velocity_.rows() > 0) velocity_.conservativeResize(cut, Eigen::NoChange);
    }
  }
  // One row per tick (the walk is generated at the bridge rate / speed).
  events_.step_s = 1.0 / config.rate_hz;
  const double t0 = st.trial.samples() > 0 ? st.trial.time_s(0) : 0.0;
  if (loop) events_.loop_period_s = static_cast<double>(angles_.rows()) * events_.step_s;
  for (EventMark m : st.trial.events) {
    m.time_s -= t0;
    if (m.time_s >= 0.0 && (!loop || m.time_s < events_.loop_period_s)) events_.marks.push_back(m);
  }
  info_.subject_id = subject.subject_id;
  info_.has_velocity = exact_velocity;
  char text[96];
  std::snprintf(text, sizeof text, " seed %llu, %.4g s walk%s, %s", static_cast<unsigned long long>(config.seed),
                config.duration_s, loop ? " looping" : "", exact_velocity ? "exact velocity" : "differentiated");
  info_.description = "synthetic " + subject.subject_id + text;
}

bool SyntheticSource::read(std::uint64_t tick, RawReading& out) {
  const auto n = static_cast<std::uint64_t>(angles_.rows());
  if (!loop_ && tick >= n) return false;
  const auto i = static_cast<Eigen::Index>(tick % n);
  for (int c = 0; c < 6; ++c) {
    out.angle_rad[static_cast<std::size_t>(c)] = angles_(i, c);
    out.velocity_rad_s[static_cast<std::size_t>(c)] = velocity_.rows() > 0 ? velocity_(i, c) : 0.0;
  }
  return true;
}

}  // namespace gaitcast::bridge

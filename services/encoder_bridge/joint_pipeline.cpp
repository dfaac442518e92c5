#include "encoder_bridge/joint_pipeline.hpp"

#include <cmath>
#include <stdexcept>

namespace gaitcast::bridge {

JointPipeline::JointPipeline(std::unique_ptr<JointSource> source, double rate_hz, double cutoff_hz)
    : source_(std::move(source)), rate_hz_(rate_hz) {
  if (!source_) throw std::invalid_argument("JointPipeline: null source");
  if (!source_->info().has_velocity) {
    for (int c = 0; c < 6; ++c) diff_.emplace_back(rate_hz, cutoff_hz);
    delay_s_ = diff_.front().group_delay_s();
    delay_ns_ = std::llround(delay_s_ * 1e9);
    delay_samples_ = static_cast<double>(delay_ns_) * 1e-9 * rate_hz;
    // A 2nd-order low-pass settles to ~1 % within about four group delays.
    settle_ticks_ = static_cast<int>(std::ceil(4.0 * delay_samples_)) + 2;
    settling_.fill(settle_ticks_);
  }
  ring_.assign(static_cast<std::size_t>(std::ceil(delay_samples_)) + 2, {});
}

JointPipeline::Produced JointPipeline::produce(std::uint64_t tick, std::int64_t tick_mono_ns,
                                               std::int64_t mono_to_wall_ns, msg::JointState& out) {
  if (!source_->read(tick, reading_)) return Produced::kEnded;
  ++ticks_seen_;
  head_ = (head_ + 1) % ring_.size();
  ring_[head_] = reading_.angle_rad;

  const std::int64_t stamp = tick_mono_ns - delay_ns_;
  out.subject_id(source_->info().subject_id);
  out.seq(tick + 1);
  out.stamp_ns(stamp);
  out.wall_stamp_ns(stamp + mono_to_wall_ns);
  out.source_delay_ns(delay_ns_);

  // Angle at tick - d: linear interpolation between the two ring entries around it.
  const auto back = static_cast<std::size_t>(std::floor(delay_samples_));
  const double frac = delay_samples_ - static_cast<double>(back);
  const std::size_t n = ring_.size();
  const bool history = ticks_seen_ > back + (frac > 0.0 ? 1 : 0);
  const auto& newer = ring_[(head_ + n - back) % n];
  const auto& older = ring_[(head_ + n - back - 1) % n];
  for (int c = 0; c < 6; ++c) {
    const auto i = static_cast<std::size_t>(c);
    const double a = frac > 0.0 ? (1.0 - frac) * newer[i] + frac * older[i] : newer[i];
    const bool angle_ok = history && std::isfinite(a);
    out.angle_rad()[i] = angle_ok ? a : 0.0;
    out.angle_valid()[i] = angle_ok;

    if (diff_.empty()) {
      const double v = reading_.velocity_rad_s[i];
      out.velocity_rad_s()[i] = std::isfinite(v) ? v : 0.0;
      out.velocity_valid()[i] = std::isfinite(v);
      continue;
    }
    const double q = reading_.angle_rad[i];
    if (!std::isfinite(q)) {  // missing reading: restart the filter when data returns
      diff_[i].reset();
      settling_[i] = settle_ticks_;
      out.velocity_rad_s()[i] = 0.0;
      out.velocity_valid()[i] = false;
      continue;
    }
    const double v = diff_[i].step(q);
    if (settling_[i] > 0) --settling_[i];
    out.velocity_rad_s()[i] = settling_[i] == 0 ? v : 0.0;
    out.velocity_valid()[i] = settling_[i] == 0;
  }
  if (ticks_seen_ <= static_cast<std::uint64_t>(settle_ticks_)) {
    bool any = false;
    for (bool v : out.velocity_valid()) any = any || v;
    if (!any) return Produced::kWarmingUp;
  }
  return Produced::kSample;
}

}  // namespace gaitcast::bridge

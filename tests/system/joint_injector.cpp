#include "joint_injector.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

#include "runtime/clock.hpp"
#include "dds/topic_names.hpp"
#include "encoder_bridge/bridge_config.hpp"
#include "encoder_bridge/synthetic_source.hpp"

namespace gaitcast::system_test {

namespace {
// The walk the bridge's synthetic source makes with its default settings (bridge_config.cpp).
SynthConfig default_walk(std::uint64_t seed) {
  const bridge::BridgeConfig c;
  SynthConfig synth;
  synth.duration_s = 60;
  synth.rate_hz = c.rate_hz;
  synth.seed = seed;
  synth.noise_deg = c.synthetic_noise_deg;
  return synth;
}
}  // namespace

JointInjector::JointInjector(const dds::ParticipantPtr& participant, const std::string& subject, std::uint64_t seed)
    : JointInjector(participant, subject, seed, default_walk(seed)) {}

JointInjector::JointInjector(const dds::ParticipantPtr& participant, const std::string& subject, std::uint64_t seed,
                             const SynthConfig& walk)
    : topic_(participant, dds::kJointStateTopic),
      writer_(topic_, dds::StreamKind::kSensor),
      subject_(subject),
      t0_ns_(runtime::mono_ns()) {
  const bridge::BridgeConfig c;
  SynthConfig w = walk;
  w.rate_hz = 100.0;  // one reading per period_ns()
  const SynthSubject who = random_subject("synth01", seed);
  truth_ = synthesize_walk(who, w).truth;
  pipeline_ = std::make_unique<bridge::JointPipeline>(std::make_unique<bridge::SyntheticSource>(who, w, false, true),
                                                      c.rate_hz, c.cutoff_hz);
}

JointInjector::Truth JointInjector::truth_at(std::int64_t stamp_ns) const {
  const double pos = walk_time(stamp_ns) * 100.0;
  const auto n = truth_.phase_l.size();
  const auto i = std::clamp<Eigen::Index>(static_cast<Eigen::Index>(std::floor(pos)), 0, n - 2);
  const double a = std::clamp(pos - static_cast<double>(i), 0.0, 1.0);
  auto lerp = [&](const Eigen::VectorXd& x) { return x(i) * (1.0 - a) + x(i + 1) * a; };
  return {lerp(truth_.phase_l), lerp(truth_.phase_r), lerp(truth_.phase_rate_hz)};
}

msg::JointState JointInjector::next() {
  msg::JointState js;
  for (;;) {
    const std::int64_t due = t0_ns_ + static_cast<std::int64_t>(tick_) * period_ns();
    const auto produced = pipeline_->produce(tick_++, due, 0, js);
    if (produced == bridge::JointPipeline::Produced::kSample) break;
  }
  js.subject_id(subject_);
  js.publish_mono_ns(runtime::mono_ns());
  last_ = js;
  return js;
}

void JointInjector::publish(const msg::JointState& sample) {
  msg::JointState copy = sample;
  copy.publish_mono_ns(runtime::mono_ns());
  writer_.write(copy);
}

void JointInjector::publish_good(int count) {
  for (int i = 0; i < count; ++i) {
    publish(next());
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

}  // namespace gaitcast::system_test

#include "joint_injector.hpp"

#include <thread>

#include "common/clock.hpp"
#include "dds/topic_names.hpp"
#include "encoder_bridge/bridge_config.hpp"

namespace gaitcast::system_test {

JointInjector::JointInjector(const dds::ParticipantPtr& participant, const std::string& subject, std::uint64_t seed)
    : topic_(participant, dds::kJointStateTopic),
      writer_(topic_, dds::StreamKind::kSensor),
      subject_(subject),
      t0_ns_(svc::mono_ns()) {
  bridge::BridgeConfig c;
  c.synthetic_subjects = 1;
  c.synthetic_seed = seed;
  c.synthetic_walk_s = 60;
  auto pipelines = bridge::make_pipelines(c);
  pipeline_ = std::move(pipelines.front());
}

msg::JointState JointInjector::next() {
  msg::JointState js;
  for (;;) {
    const std::int64_t due = t0_ns_ + static_cast<std::int64_t>(tick_) * period_ns();
    const auto produced = pipeline_->produce(tick_++, due, 0, js);
    if (produced == bridge::JointPipeline::Produced::kSample) break;
  }
  js.subject_id(subject_);
  js.publish_mono_ns(svc::mono_ns());
  last_ = js;
  return js;
}

void JointInjector::publish(const msg::JointState& sample) {
  msg::JointState copy = sample;
  copy.publish_mono_ns(svc::mono_ns());
  writer_.write(copy);
}

void JointInjector::publish_good(int count) {
  for (int i = 0; i < count; ++i) {
    publish(next());
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

}  // namespace gaitcast::system_test

#include "system_support.hpp"

#include <algorithm>
#include <thread>

#include <gtest/gtest.h>

#include "svc/conversions.hpp"
#include "dds/topic_names.hpp"
#include "model/model_io.hpp"

namespace gaitcast::system_test {

std::string model_path() { return GAITCAST_SYSTEM_MODEL; }

dds::ParticipantPtr test_participant(int domain, const std::string& name) {
  dds::ParticipantConfig pc;
  pc.domain_id = static_cast<std::uint32_t>(domain);
  pc.name = name;
  pc.loopback_transports = dds::LoopbackTransports::kUdp;
  return dds::Participant::create(pc);
}

bool wait_until(const std::function<bool()>& condition, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!condition()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(10ms);
  }
  return true;
}

using Requester = dds::Requester<msg::HorizonRequestPubSubType, msg::HorizonReplyPubSubType>;

struct Observer::Impl {
  mutable std::mutex mutex;
  std::vector<msg::GaitState> states;
  std::vector<msg::GaitEvents> events;
  std::map<std::string, msg::ServiceStatus> status;
  std::unique_ptr<dds::Topic<msg::GaitStatePubSubType>> st;
  std::unique_ptr<dds::Topic<msg::GaitEventsPubSubType>> ev;
  std::unique_ptr<dds::Topic<msg::ServiceStatusPubSubType>> ss;
  std::unique_ptr<dds::Topic<msg::HorizonRequestPubSubType>> rq;
  std::unique_ptr<dds::Topic<msg::HorizonReplyPubSubType>> rp;
  std::unique_ptr<dds::Reader<msg::GaitStatePubSubType>> state_reader;
  std::unique_ptr<dds::Reader<msg::GaitEventsPubSubType>> events_reader;
  std::unique_ptr<dds::Reader<msg::ServiceStatusPubSubType>> status_reader;
  std::unique_ptr<Requester> requester;
};

Observer::Observer(int domain, const std::string& client_id, bool udp_only) : impl_(std::make_unique<Impl>()) {
  dds::ParticipantConfig pc;  // no profile: the loopback-only QoS built in code
  pc.domain_id = static_cast<std::uint32_t>(domain);
  pc.name = "system-test-observer";
  pc.loopback_transports = udp_only ? dds::LoopbackTransports::kUdp : dds::LoopbackTransports::kUdpAndShm;
  participant_ = dds::Participant::create(pc);
  Impl& i = *impl_;
  i.st = std::make_unique<dds::Topic<msg::GaitStatePubSubType>>(participant_, dds::kGaitStateTopic);
  i.ev = std::make_unique<dds::Topic<msg::GaitEventsPubSubType>>(participant_, dds::kGaitEventsTopic);
  i.ss = std::make_unique<dds::Topic<msg::ServiceStatusPubSubType>>(participant_, dds::kServiceStatusTopic);
  i.rq = std::make_unique<dds::Topic<msg::HorizonRequestPubSubType>>(participant_, dds::kHorizonRequestTopic);
  i.rp = std::make_unique<dds::Topic<msg::HorizonReplyPubSubType>>(participant_, dds::kHorizonReplyTopic);
  // Deep reader histories: the comparison with the reference needs every state.
  i.state_reader = std::make_unique<dds::Reader<msg::GaitStatePubSubType>>(
      *i.st, dds::StreamKind::kEstimate, [this](msg::GaitState&& s, const dds::fdds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(impl_->mutex);
        impl_->states.push_back(std::move(s));
      });
  i.events_reader = std::make_unique<dds::Reader<msg::GaitEventsPubSubType>>(
      *i.ev, dds::StreamKind::kEstimate, [this](msg::GaitEvents&& e, const dds::fdds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(impl_->mutex);
        impl_->events.push_back(std::move(e));
      });
  i.status_reader = std::make_unique<dds::Reader<msg::ServiceStatusPubSubType>>(
      *i.ss, dds::StreamKind::kStatus, [this](msg::ServiceStatus&& s, const dds::fdds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(impl_->mutex);
        impl_->status[s.service().to_string() + "/" + s.instance().to_string()] = std::move(s);
      });
  i.requester = std::make_unique<Requester>(*i.rq, *i.rp, client_id);
}

Observer::~Observer() = default;

std::vector<msg::GaitState> Observer::states(const std::string& subject) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  std::vector<msg::GaitState> out;
  for (const auto& s : impl_->states) {
    if (subject.empty() || s.subject_id().to_string() == subject) out.push_back(s);
  }
  return out;
}

std::vector<msg::GaitEvents> Observer::events(const std::string& subject) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  std::vector<msg::GaitEvents> out;
  for (const auto& e : impl_->events) {
    if (subject.empty() || e.subject_id().to_string() == subject) out.push_back(e);
  }
  return out;
}

std::optional<msg::ServiceStatus> Observer::status(const std::string& service, const std::string& instance) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  auto it = impl_->status.find(service + "/" + instance);
  if (it == impl_->status.end()) return std::nullopt;
  return it->second;
}

bool Observer::wait_status(const std::string& service, const std::string& instance,
                           const std::function<bool(const msg::ServiceStatus&)>& condition,
                           std::chrono::milliseconds timeout) const {
  return wait_until([&] {
    auto s = status(service, instance);
    return s && condition(*s);
  }, timeout);
}

std::uint64_t Observer::reason_count(const std::string& service, const std::string& reason, const std::string& instance) const {
  auto s = status(service, instance);
  if (!s) return 0;
  for (const auto& r : s->rejected_by_reason()) {
    if (r.reason().to_string() == reason) return r.count();
  }
  return 0;
}

std::optional<msg::HorizonReply> Observer::ask(const std::string& subject, const std::vector<double>& horizons,
                                               std::uint32_t signals, std::chrono::milliseconds timeout) {
  msg::HorizonRequest rq;
  rq.subject_id(subject);
  rq.horizons_s(horizons);
  rq.signal_mask(signals);
  return impl_->requester->call(rq, timeout);
}

bool Observer::wait_for_prediction_service(std::chrono::milliseconds timeout) {
  return impl_->requester->wait_for_service(timeout);
}
bool Observer::wait_for_state_writer(std::chrono::milliseconds timeout) {
  return impl_->state_reader->wait_for_writers(1, timeout);
}
bool Observer::wait_for_events_writer(std::chrono::milliseconds timeout) {
  return impl_->events_reader->wait_for_writers(1, timeout);
}

Launcher::Launcher(int domain, const std::string& tag) : domain_(domain), dir_(make_temp_dir(tag)) {}

namespace {
std::vector<std::string> with(std::vector<std::string> base, const std::vector<std::string>& extra) {
  base.insert(base.end(), extra.begin(), extra.end());
  return base;
}
}  // namespace

std::unique_ptr<Process> Launcher::estimator(std::vector<std::string> extra, const std::string& log) {
  return std::make_unique<Process>(
      "gaitcast-estimator", with({"--model", model_path(), "--domain", std::to_string(domain_), "--log-level", "debug"}, extra),
      dir_ + "/" + log + "-" + std::to_string(++count_) + ".log");
}

std::unique_ptr<Process> Launcher::prediction(std::vector<std::string> extra, const std::string& log) {
  return std::make_unique<Process>(
      "gaitcast-prediction", with({"--model", model_path(), "--domain", std::to_string(domain_), "--log-level", "debug"}, extra),
      dir_ + "/" + log + "-" + std::to_string(++count_) + ".log");
}

std::unique_ptr<Process> Launcher::bridge(std::vector<std::string> extra, const std::string& log) {
  return std::make_unique<Process>("gaitcast-encoder-bridge", with({"--domain", std::to_string(domain_)}, extra),
                                   dir_ + "/" + log + "-" + std::to_string(++count_) + ".log");
}

Reference compute_reference(const bridge::BridgeConfig& config, std::size_t subject_index, const EstimatorConfig& mhe,
                            const std::vector<msg::GaitState>& states_in) {
  Reference ref;
  std::vector<msg::GaitState> states = states_in;
  std::sort(states.begin(), states.end(), [](const auto& a, const auto& b) { return a.seq() < b.seq(); });
  if (states.empty() || states.front().seq() != 1) {
    ADD_FAILURE() << "the first GaitState was not received; cannot replay the reference";
    return ref;
  }
  auto model = std::make_shared<const GaitModel>(load_model(model_path()));
  GaitEstimator estimator(model, mhe);
  auto pipelines = bridge::make_pipelines(config);
  auto& pipeline = *pipelines.at(subject_index);
  const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 / config.rate_hz));
  std::vector<msg::JointState> joints;  // by tick
  std::uint64_t max_seq = 0;
  for (const auto& s : states) max_seq = std::max(max_seq, s.joint_seq());
  for (std::uint64_t tick = 0; tick < max_seq; ++tick) {
    msg::JointState js;
    pipeline.produce(tick, static_cast<std::int64_t>(tick) * period_ns, 0, js);
    joints.push_back(js);
  }
  const std::int64_t origin = states.front().stamp_ns();
  for (const auto& s : states) {
    if (s.bridging_gap()) {
      ++ref.skipped;
      continue;
    }
    msg::JointState js = joints.at(s.joint_seq() - 1);
    js.stamp_ns(s.stamp_ns());  // the bridge's clock; values do not depend on it
    svc::JointInput in;
    if (auto reason = svc::from_msg(js, origin, in)) {
      ADD_FAILURE() << "regenerated JointState " << s.joint_seq() << " rejected: " << svc::to_string(*reason);
      continue;
    }
    EXPECT_EQ(estimator.step(in.velocity), SampleVerdict::Accepted);
    ref.estimates[s.seq()] = estimator.estimate();
    ref.angles[s.seq()] = in.angle_rad;
    ref.angle_valid[s.seq()] = in.angle_valid;
  }
  return ref;
}

}  // namespace gaitcast::system_test

#include "prediction/prediction_app.hpp"

#include <chrono>

#include "runtime/clock.hpp"
#include "svc/conversions.hpp"
#include "dds/topic_names.hpp"

namespace gaitcast::prediction {

namespace {
using namespace std::chrono_literals;
// G32 item 4: how far behind the last joint sample a new writer's state is still an overlap.
constexpr std::uint64_t kTakeoverOverlapSeq = 1000;
std::chrono::steady_clock::duration seconds(double s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(s));
}
}  // namespace

PredictionApp::PredictionApp(const PredictionConfig& config, svc::ServiceContext& ctx)
    : config_(config),
      ctx_(ctx),
      model_(svc::load_model_file(config.model, "prediction.model")),
      predictor_(*model_.model, predictor_config(config)),
      store_(static_cast<std::size_t>(config.max_subjects)),
      mismatch_log_(seconds(config.common.warn_interval_s)),
      reject_log_(seconds(config.common.warn_interval_s)),
      states_(static_cast<std::size_t>(config.queue_depth)),
      requests_(static_cast<std::size_t>(config.queue_depth)) {
  ctx_.log->info("model {} ({}): m = {}", config_.model, model_.id, model_.model->modes());
  const int n = state_size(model_.model->modes());
  scratch_.est.x.resize(n);
  scratch_.est.P.resize(n, n);
  events_msg_.legs();  // fixed arrays: nothing to size

  participant_ = dds::Participant::create(svc::participant_config(config_.common, "gaitcast-prediction"));
  status_ = std::make_unique<svc::StatusPublisher>(participant_, "prediction", config_.common.instance);
  events_topic_ = std::make_unique<dds::Topic<msg::GaitEventsPubSubType>>(participant_, dds::kGaitEventsTopic);
  events_writer_ = std::make_unique<dds::Writer<msg::GaitEventsPubSubType>>(*events_topic_, dds::StreamKind::kEstimate);
  if (config_.monitor_hz > 0.0) {
    monitor_topic_ = std::make_unique<dds::Topic<msg::GaitEventsPubSubType>>(participant_, dds::kGaitEventsMonitorTopic);
    monitor_writer_ = std::make_unique<dds::Writer<msg::GaitEventsPubSubType>>(*monitor_topic_, dds::StreamKind::kEstimate);
  }
  request_topic_ = std::make_unique<dds::Topic<msg::HorizonRequestPubSubType>>(participant_, dds::kHorizonRequestTopic);
  reply_topic_ = std::make_unique<dds::Topic<msg::HorizonReplyPubSubType>>(participant_, dds::kHorizonReplyTopic);
  replier_ = std::make_unique<Replier>(*request_topic_, *reply_topic_,
                                       [this](Replier::Incoming&& in) { requests_.push(std::move(in)); });
  state_topic_ = std::make_unique<dds::Topic<msg::GaitStatePubSubType>>(participant_, dds::kGaitStateTopic);
  state_reader_ = std::make_unique<dds::Reader<msg::GaitStatePubSubType>>(
      *state_topic_, dds::StreamKind::kEstimate, [this](msg::GaitState&& s, const dds::fdds::SampleInfo& info) {
        // Moved, never default-constructed: fastddsgen's default constructors register every
        // TypeObject of the IDL (tens of microseconds), its copy/move constructors do not.
        states_.push(StateItem{std::move(s), runtime::mono_ns(), info.sample_identity.writer_guid()});
      });
  const int instances = state_reader_->get().get_qos().resource_limits().max_instances;
  if (instances > 0 && instances < config_.max_subjects) {
    ctx_.log->warn("the gait_state reader QoS ({}) holds at most {} instances: subjects beyond that are "
                   "rejected (resource_limit); raise max_instances in the profile or lower prediction.max_subjects",
                   state_reader_->qos_source(), instances);
  }
  threads_.emplace_back([this] { state_loop(); });
  for (int i = 0; i < config_.request_workers; ++i) threads_.emplace_back([this, i] { request_loop(2 + i); });
  ctx_.log->info("serving events and horizons (max age {} s, max horizon {} s, {} request worker(s)); domain {}",
                 config_.max_age_s, config_.max_horizon_s, config_.request_workers, config_.common.domain_id);
}

PredictionApp::~PredictionApp() {
  watchdog_.stop_monitor();
  // Readers first so nothing new is queued, then the threads, then the writers.
  state_reader_.reset();
  states_.close();
  requests_.close();
  for (auto& t : threads_) t.join();
}

void PredictionApp::state_loop() {
  const auto timeout_ns = static_cast<std::int64_t>(config_.subject_timeout_s * 1e9);
  const auto max_age_ns = static_cast<std::int64_t>(config_.max_age_s * 1e9);
  std::int64_t next_expiry = runtime::mono_ns() + 1'000'000'000;
  for (;;) {
    auto item = states_.pop_for(std::chrono::milliseconds(100));
    if (item) item->queued_ns = queued_ns(*item);
    if (item && runtime::mono_ns() - (item->receipt_ns - item->queued_ns) > max_age_ns) {
      // G31: behind by more than a reply may be (estimate_stale): events from it would be old
      // data served as fresh. Dropping it is what lets the queue catch up. G34: time queued on
      // the way (a stalled link trickling old states out) counts as age too.
      ++stale_dropped_;
    } else if (item) {
      watchdog_.begin(1, runtime::mono_ns());
      handle_state(*item);
      watchdog_.end(1);
    } else if (states_.closed()) {
      return;
    }
    const std::int64_t now = runtime::mono_ns();
    if (now < next_expiry) continue;
    next_expiry = now + 1'000'000'000;
    for (const auto& id : store_.expire(now - timeout_ns)) {
      tracks_.erase(id);
      transit_.erase(id);
      ctx_.log->info("subject {}: no estimate for {} s, forgotten", id, config_.subject_timeout_s);
    }
  }
}

std::int64_t PredictionApp::queued_ns(const StateItem& item) {
  const std::string_view id(item.state.subject_id().c_str(), item.state.subject_id().size());
  auto it = transit_.find(id);
  if (it == transit_.end()) {
    // Bounded like tracks_: a subject over the limit is refused by handle_state anyway.
    if (transit_.size() >= static_cast<std::size_t>(config_.max_subjects)) return 0;
    it = transit_.emplace(std::string(id), Transit{item.writer, TransitDelay{}}).first;
  } else if (it->second.writer != item.writer) {
    it->second.writer = item.writer;
    it->second.delay.reset();
  }
  return it->second.delay.excess(item.state.publish_mono_ns(), item.receipt_ns);
}

void PredictionApp::handle_state(StateItem& item) {
  const msg::GaitState& s = item.state;
  const std::string_view id(s.subject_id().c_str(), s.subject_id().size());
  if (s.model_id() != model_.id) {
    reasons_.add(svc::Reason::kModelMismatch);
    mismatch_log_.warn(*ctx_.log, "subject '{}': GaitState from model '{}' but this service runs '{}'; ignored", id,
                       s.model_id().to_string(), model_.id);
    return;
  }
  if (auto reason = svc::from_msg(s, model_.model->modes(), scratch_.est, scratch_.angle_rad, scratch_.angle_valid)) {
    reasons_.add(*reason);
    reject_log_.warn(*ctx_.log, "subject '{}': GaitState seq {} rejected ({})", id, s.seq(), svc::to_string(*reason));
    return;
  }
  auto it = tracks_.find(id);
  if (it == tracks_.end()) {
    if (tracks_.size() >= static_cast<std::size_t>(config_.max_subjects)) {
      reasons_.add(svc::Reason::kSubjectLimit);
      return;
    }
    it = tracks_.emplace(std::string(id), Track{item.writer, 0, 0, 0, runtime::MonitorDecimator(config_.monitor_hz)}).first;
  } else if (it->second.writer != item.writer) {
    // A restarted (or moved) estimator: its seq starts again.
    ctx_.log->info("subject {}: estimates now come from another estimator instance", id);
    it->second.writer = item.writer;
    it->second.last_seq = s.seq();
    // G32 item 4: at a takeover both instances may have estimated the same joint sample; its
    // events go out once. (Far behind is a restarted bridge, whose joint_seq starts again.)
    const std::uint64_t last_joint = it->second.last_joint_seq;
    if (s.joint_seq() <= last_joint && last_joint - s.joint_seq() < kTakeoverOverlapSeq) {
      reasons_.add(svc::Reason::kDuplicate);
      return;
    }
  } else if (s.seq() == it->second.last_seq) {
    reasons_.add(svc::Reason::kDuplicate);
    return;
  } else if (s.seq() < it->second.last_seq) {
    reasons_.add(svc::Reason::kOutOfOrder);
    return;
  }
  Track& track = it->second;
  track.last_seq = s.seq();
  track.last_joint_seq = s.joint_seq();

  scratch_.usable = svc::usable(s);
  scratch_.locked = s.locked();
  scratch_.bridging_gap = s.bridging_gap();
  scratch_.mode = s.mode();
  scratch_.state_seq = s.seq();
  scratch_.stamp_ns = s.stamp_ns();
  scratch_.receipt_mono_ns = item.receipt_ns - item.queued_ns;  // G34: replies' age includes it

  // Events first: they are what a controller waits for.
  events_msg_.subject_id(s.subject_id());
  events_msg_.seq(++track.events_seq);
  events_msg_.stamp_ns(s.stamp_ns());
  events_msg_.wall_stamp_ns(s.wall_stamp_ns());
  events_msg_.state_seq(s.seq());
  events_msg_.joint_seq(s.joint_seq());
  events_msg_.joint_publish_mono_ns(s.joint_publish_mono_ns());
  events_msg_.locked(s.locked());
  events_msg_.bridging_gap(s.bridging_gap());
  if (scratch_.usable) {
    predictor_.predict_events(scratch_.est, events_);
    svc::to_msg(events_, scratch_.est, s.stamp_ns(), events_msg_);
  } else {
    svc::clear_events(events_msg_);
  }
  const std::int64_t now = runtime::mono_ns();
  events_msg_.publish_mono_ns(now);
  if (events_writer_->write(events_msg_) == dds::WriteStatus::kOk) {
    ++events_published_;
    if (monitor_writer_ && track.monitor.due(s.stamp_ns())) monitor_writer_->write(events_msg_);  // G55
  } else {
    ++publish_failures_;
  }
  latency_.add(now - item.receipt_ns);
  if (!store_.update(id, scratch_)) reasons_.add(svc::Reason::kSubjectLimit);
  // scratch_ now holds the subject's previous state (same sizes): reused next time.
  if (scratch_.est.x.size() != state_size(model_.model->modes())) {
    scratch_.est.x.resize(state_size(model_.model->modes()));
    scratch_.est.P.resize(scratch_.est.x.size(), scratch_.est.x.size());
  }
}

void PredictionApp::request_loop(int watchdog_slot) {
  RequestHandler handler(predictor_, store_, config_.max_age_s, config_.max_horizon_s);
  msg::HorizonReply reply;
  for (;;) {
    auto in = requests_.pop_for(std::chrono::milliseconds(100));
    if (!in) {
      if (requests_.closed()) return;
      continue;
    }
    watchdog_.begin(watchdog_slot, runtime::mono_ns());
    if (!handler.answer(in->request, runtime::mono_ns(), reply)) {
      ++bad_requests_;
      reasons_.add(svc::Reason::kBadRequest);
    }
    if (replier_->reply(reply, in->identity) == dds::WriteStatus::kOk) {
      ++replies_published_;
    } else {
      ++publish_failures_;
    }
    watchdog_.end(watchdog_slot);
  }
}

void PredictionApp::publish_status() {
  const dds::ReaderCounters sc = state_reader_->counters();
  const dds::ReaderCounters rc = replier_->request_reader().counters();
  const std::uint64_t oob = sc.out_of_bounds + rc.out_of_bounds;
  const std::uint64_t bad = sc.callback_errors + rc.callback_errors + state_topic_->deserialize_failures() +
                            request_topic_->deserialize_failures();
  reasons_.add(svc::Reason::kOutOfBounds, oob - reader_oob_);
  reasons_.add(svc::Reason::kMalformed, bad - reader_malformed_);
  reasons_.add(svc::Reason::kResourceLimit, sc.rejected + rc.rejected - reader_rejected_);
  reader_oob_ = oob;
  reader_malformed_ = bad;
  reader_rejected_ = sc.rejected + rc.rejected;
  const std::int64_t now = runtime::mono_ns();
  const auto counts = store_.counts(now, static_cast<std::int64_t>(config_.max_age_s * 1e9));
  svc::StatusReport r;
  r.subjects = counts.subjects;
  r.received = sc.received + rc.received;
  const std::uint64_t stale_dropped = stale_dropped_.load();
  r.dropped = states_.dropped() + requests_.dropped() + stale_dropped;
  r.published = events_published_.load() + replies_published_.load();
  r.latency = latency_.take();
  // Dropping since the last status (not ever: the service recovers by itself, G31).
  const bool dropping = r.dropped > dropped_seen_;
  dropped_seen_ = r.dropped;
  r.health = counts.stale > 0 || publish_failures_.load() > 0 || dropping ? msg::HEALTH_DEGRADED : msg::HEALTH_OK;
  r.detail = std::to_string(counts.usable) + "/" + std::to_string(counts.subjects) + " subjects usable, " +
             std::to_string(counts.stale) + " stale; " + std::to_string(replies_published_.load()) + " replies";
  if (stale_dropped > 0) r.detail += "; " + std::to_string(stale_dropped) + " states older than max_age_s dropped";
  status_->publish(r, reasons_);
}

int PredictionApp::run() {
  const auto period = seconds(config_.common.status_period_s);
  watchdog_.start_monitor(config_.common.stall_timeout_s, "prediction");
  publish_status();
  while (!ctx_.stop.wait_for(period)) {
    watchdog_.begin(0, runtime::mono_ns());
    publish_status();
    watchdog_.end(0);
  }
  publish_status();
  return 0;
}

}  // namespace gaitcast::prediction

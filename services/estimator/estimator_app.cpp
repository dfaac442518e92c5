#include "estimator/estimator_app.hpp"

#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include "runtime/clock.hpp"
#include "dds/topic_names.hpp"

namespace gaitcast::estimator {

namespace {
std::chrono::steady_clock::duration seconds(double s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(s));
}
}  // namespace

EstimatorApp::EstimatorApp(const EstimatorServiceConfig& config, svc::ServiceContext& ctx)
    : config_(config),
      ctx_(ctx),
      model_(svc::load_model_file(config.model, "estimator.model")),
      limit_log_(seconds(config.common.warn_interval_s)),
      error_log_(seconds(config.common.warn_interval_s)) {
  predictor_ = std::make_unique<Predictor>(*model_.model);
  shared_.model = model_.model;
  shared_.model_id = model_.id;
  shared_.mhe = config_.mhe;
  shared_.predictor = predictor_.get();
  shared_.period_ns = static_cast<std::int64_t>(std::llround(1e9 / config_.rate_hz));
  shared_.bridge_max_ns = static_cast<std::int64_t>(config_.bridge_max_s * 1e9);
  shared_.gap_after_ns = static_cast<std::int64_t>(config_.gap_after_s * 1e9);
  shared_.frozen_after_ns = static_cast<std::int64_t>(config_.frozen_after_s * 1e9);
  shared_.inbox_depth = static_cast<std::size_t>(config_.inbox_depth);
  shared_.event_inbox_depth = static_cast<std::size_t>(config_.event_inbox_depth);
  if (config_.common.ownership == "exclusive") {
    shared_.takeover_hold_ns = static_cast<std::int64_t>(config_.takeover_hold_s * 1e9);
  }
  shared_.event_clock_window_ns = static_cast<std::int64_t>(config_.event_clock_window_s * 1e9);
  ctx_.log->info("model {} ({}): m = {}, K = {}", config_.model, model_.id, model_.model->modes(),
                 model_.model->harmonics());

  participant_ = dds::Participant::create(svc::participant_config(config_.common, "gaitcast-estimator"));
  status_ = std::make_unique<svc::StatusPublisher>(participant_, "estimator", config_.common.instance);
  state_topic_ = std::make_unique<dds::Topic<msg::GaitStatePubSubType>>(participant_, dds::kGaitStateTopic);
  state_writer_ = std::make_unique<dds::Writer<msg::GaitStatePubSubType>>(*state_topic_, dds::StreamKind::kEstimate);
  shared_.publish = [w = state_writer_.get()](const msg::GaitState& s) { return w->write(s) == dds::WriteStatus::kOk; };
  if (config_.monitor_hz > 0.0) {
    monitor_topic_ = std::make_unique<dds::Topic<msg::GaitStatePubSubType>>(participant_, dds::kGaitStateMonitorTopic);
    monitor_writer_ = std::make_unique<dds::Writer<msg::GaitStatePubSubType>>(*monitor_topic_, dds::StreamKind::kEstimate);
    shared_.monitor_hz = config_.monitor_hz;
    shared_.publish_monitor = [w = monitor_writer_.get()](const msg::GaitState& s) { w->write(s); };
  }

  int workers = config_.workers;
  if (workers == 0) workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  pool_ = std::make_unique<WorkerPool>(workers, static_cast<std::size_t>(config_.max_subjects) + 1, watchdog_, 1,
                                       config_.max_steps_per_s);

  joint_topic_ = std::make_unique<dds::Topic<msg::JointStatePubSubType>>(participant_, dds::kJointStateTopic);
  auto callback = [this](msg::JointState&& s, const dds::fdds::SampleInfo&) { on_sample(std::move(s)); };
  const std::string filter = shard_filter(config_);
  if (filter.empty()) {
    joint_reader_ = std::make_unique<dds::Reader<msg::JointStatePubSubType>>(*joint_topic_, dds::StreamKind::kSensor, callback);
  } else {
    // Other shards' subjects are dropped on receipt by the id filter (common/dds/id_filter.hpp)
    // after reading their subject_id from the payload: no deserialization, no queueing.
    auto filtered = joint_topic_->filtered(std::string(dds::kJointStateTopic) + "/shard/" + config_.common.instance,
                                           filter, {});
    joint_reader_ = std::make_unique<dds::Reader<msg::JointStatePubSubType>>(filtered, dds::StreamKind::kSensor, callback);
  }
  // Sensed gait events: the same shard filter (subject_id is the first member of both types).
  event_topic_ = std::make_unique<dds::Topic<msg::SensedGaitEventPubSubType>>(participant_, dds::kSensedEventTopic);
  auto event_callback = [this](msg::SensedGaitEvent&& s, const dds::fdds::SampleInfo&) { on_event(std::move(s)); };
  if (filter.empty()) {
    event_reader_ = std::make_unique<dds::Reader<msg::SensedGaitEventPubSubType>>(*event_topic_, dds::StreamKind::kEvent,
                                                                                   event_callback);
  } else {
    auto filtered = event_topic_->filtered(std::string(dds::kSensedEventTopic) + "/shard/" + config_.common.instance,
                                           filter, {});
    event_reader_ = std::make_unique<dds::Reader<msg::SensedGaitEventPubSubType>>(filtered, dds::StreamKind::kEvent,
                                                                                   event_callback);
  }
  const int instances = joint_reader_->get().get_qos().resource_limits().max_instances;
  if (instances > 0 && instances < config_.max_subjects) {
    ctx_.log->warn("the joint_state reader QoS ({}) holds at most {} instances: subjects beyond that are "
                   "rejected (resource_limit); raise max_instances in the profile or lower estimator.max_subjects",
                   joint_reader_->qos_source(), instances);
  }
  ctx_.log->info("sensed events on '{}' ({}); outside {} s of a subject's joint stamps: clock mismatch",
                 dds::kSensedEventTopic, event_reader_->qos_source(), config_.event_clock_window_s);
  if (config_.common.ownership == "exclusive") {
    ctx_.log->info("exclusive ownership (G32): strength {}, a subject published once locked for {} s",
                   config_.common.ownership_strength, config_.takeover_hold_s);
  }
  ctx_.log->info("{} worker(s), up to {} subjects, {} Hz per subject, {}; shard: {}; domain {}", workers,
                 config_.max_subjects, config_.rate_hz,
                 config_.max_steps_per_s > 0 ? "at most " + std::to_string(config_.max_steps_per_s) + " steps/s"
                                             : std::string("no step budget"),
                 filter.empty() ? "all subjects" : filter, config_.common.domain_id);
}

EstimatorApp::~EstimatorApp() {
  watchdog_.stop_monitor();  // the shutdown has its own watchdog (service_main)
  joint_reader_.reset();     // no more samples, then let the workers finish what is queued
  event_reader_.reset();
  pool_.reset();
}

std::shared_ptr<SubjectSlot> EstimatorApp::find_or_create(std::string_view id) {
  {
    std::shared_lock<std::shared_mutex> lock(subjects_mutex_);
    auto it = subjects_.find(id);
    if (it != subjects_.end()) return it->second;
  }
  std::unique_lock<std::shared_mutex> lock(subjects_mutex_);
  auto it = subjects_.find(id);
  if (it != subjects_.end()) return it->second;
  if (subjects_.size() >= static_cast<std::size_t>(config_.max_subjects)) return nullptr;
  // Once per subject; the GaitEstimator itself is built by the worker.
  auto slot = std::make_shared<SubjectSlot>(std::string(id), shared_);
  subjects_.emplace(std::string(id), slot);
  return slot;
}

// DDS listener thread: hand-off only.
void EstimatorApp::on_sample(msg::JointState&& sample) {
  const std::int64_t receipt = runtime::mono_ns();
  const std::string_view id(sample.subject_id().c_str(), sample.subject_id().size());
  if (id.empty()) {
    shared_.reasons.add(svc::Reason::kBadId);
    return;
  }
  auto slot = find_or_create(id);
  if (!slot) {
    shared_.reasons.add(svc::Reason::kSubjectLimit);
    limit_log_.warn(*ctx_.log, "subject '{}' refused: estimator.max_subjects = {} reached", id, config_.max_subjects);
    return;
  }
  if (slot->post(sample, receipt)) pool_->schedule(std::move(slot));
}

void EstimatorApp::on_event(msg::SensedGaitEvent&& sample) {
  const std::string_view id(sample.subject_id().c_str(), sample.subject_id().size());
  if (id.empty()) return shared_.reasons.add(svc::Reason::kBadId);
  std::shared_ptr<SubjectSlot> slot;
  {
    std::shared_lock<std::shared_mutex> lock(subjects_mutex_);
    auto it = subjects_.find(id);
    if (it != subjects_.end()) slot = it->second;
  }
  // Events never create a subject: without its joint stream there is no clock to put them on.
  if (!slot) {
    shared_.reasons.add(svc::Reason::kEventUnknownSubject);
    limit_log_.warn(*ctx_.log, "sensed event for unknown subject '{}' (no joint_state from it) refused", id);
    return;
  }
  if (slot->post_event(sample)) pool_->schedule(std::move(slot));
}

void EstimatorApp::account_events(bool final_counts) {
  const dds::ReaderCounters ec = event_reader_->counters();
  const std::uint64_t malformed = ec.callback_errors + ec.out_of_bounds + ec.rejected + event_topic_->deserialize_failures();
  shared_.reasons.add(svc::Reason::kEventMalformed, malformed - event_reader_malformed_);
  event_reader_malformed_ = malformed;
  std::shared_lock<std::shared_mutex> lock(subjects_mutex_);
  for (const auto& [id, slot] : subjects_) {
    const SubjectSlot::EventCounts now = slot->event_counts();
    SubjectSlot::EventCounts& logged = slot->logged_event_counts();
    // Only when something other than acceptance happened: one line per stride otherwise.
    SubjectSlot::EventCounts now_refused = now, logged_refused = logged;
    now_refused.verdict[0] = logged_refused.verdict[0] = 0;
    if (final_counts ? now == SubjectSlot::EventCounts{} : now_refused == logged_refused) continue;
    std::string text;
    for (int v = 0; v < kEventVerdicts; ++v) {
      const std::uint64_t n = now.verdict[static_cast<std::size_t>(v)];
      if (n > 0) text += std::string(text.empty() ? "" : ", ") + to_string(static_cast<EventVerdict>(v)) + " " + std::to_string(n);
    }
    if (now.clock_mismatch > 0) text += ", clock_mismatch " + std::to_string(now.clock_mismatch);
    if (now.malformed > 0) text += ", malformed " + std::to_string(now.malformed);
    if (now.fused_at_lock_on > 0) text += " (" + std::to_string(now.fused_at_lock_on) + " of not_tracking fused at lock-on)";
    ctx_.log->info("subject {}: sensed events {}{}", id, text, final_counts ? " (final)" : "");
    logged = now;
  }
}

void EstimatorApp::housekeeping(std::int64_t now_ns) {
  const auto timeout_ns = static_cast<std::int64_t>(config_.subject_timeout_s * 1e9);
  std::vector<std::string> expired;
  {
    std::shared_lock<std::shared_mutex> lock(subjects_mutex_);
    for (auto& [id, slot] : subjects_) {
      const std::int64_t last = slot->last_receipt_ns();
      if (last == 0) continue;
      if (slot->bridging_possible() && now_ns - last >= shared_.gap_after_ns) {
        if (slot->post_tick(now_ns)) pool_->schedule(slot);
      } else if (now_ns - last > timeout_ns) {
        expired.push_back(id);
      }
    }
  }
  if (expired.empty()) return;
  std::unique_lock<std::shared_mutex> lock(subjects_mutex_);
  for (const auto& id : expired) {
    ctx_.log->info("subject {}: no samples for {} s, forgotten", id, config_.subject_timeout_s);
    subjects_.erase(id);
  }
}

void EstimatorApp::publish_status() {
  account_events();
  const dds::ReaderCounters rc = joint_reader_->counters();
  shared_.reasons.add(svc::Reason::kOutOfBounds, rc.out_of_bounds - reader_out_of_bounds_);
  const std::uint64_t malformed = rc.callback_errors + joint_topic_->deserialize_failures();
  shared_.reasons.add(svc::Reason::kMalformed, malformed - reader_malformed_);
  shared_.reasons.add(svc::Reason::kResourceLimit, rc.rejected - reader_rejected_);
  reader_out_of_bounds_ = rc.out_of_bounds;
  reader_malformed_ = malformed;
  reader_rejected_ = rc.rejected;
  svc::StatusReport r;
  std::uint32_t locked = 0;
  {
    std::shared_lock<std::shared_mutex> lock(subjects_mutex_);
    r.subjects = static_cast<std::uint32_t>(subjects_.size());
    for (const auto& [id, slot] : subjects_) locked += slot->locked() ? 1u : 0u;
  }
  const std::uint64_t errors = shared_.internal_errors.load();
  if (errors > internal_errors_seen_) {
    error_log_.warn(*ctx_.log, "{} internal errors while processing samples", errors - internal_errors_seen_);
    internal_errors_seen_ = errors;
  }
  r.received = rc.received;
  r.dropped = shared_.dropped.load();
  r.gaps = shared_.gaps.load();
  r.missing = shared_.missing.load();
  r.decimated = shared_.decimated.load();
  r.overruns = shared_.overruns.load();
  r.published = shared_.published.load();
  r.latency = shared_.latency.take();
  // G31: shedding since the last status means more offered than the workers can step.
  const std::int64_t now = runtime::mono_ns();
  const std::uint64_t shed = shared_.shed.load(), steps = shared_.steps.load();
  const std::uint64_t shed_period = shed - shed_seen_, steps_period = steps - steps_seen_;
  const double period_s = status_ns_ > 0 ? static_cast<double>(now - status_ns_) * 1e-9 : 0.0;
  shed_seen_ = shed;
  steps_seen_ = steps;
  status_ns_ = now;
  // A few shed samples are a scheduling hiccup (counted all the same); 1 % of the due steps is load.
  const bool overloaded = shed_period > 0 && shed_period * 100 >= shed_period + steps_period;
  const bool degraded = errors > 0 || shared_.publish_failures.load() > 0 || r.latency.p99_ns > shared_.period_ns ||
                        overloaded;
  r.health = degraded ? msg::HEALTH_DEGRADED : msg::HEALTH_OK;
  r.detail.clear();
  if (overloaded) {
    const double rate = period_s > 0 ? static_cast<double>(shed_period) / period_s : 0.0;
    const double share = 100.0 * static_cast<double>(shed_period) / static_cast<double>(shed_period + steps_period);
    r.detail = "overload: shedding " + std::to_string(std::llround(rate)) + " steps/s (" +
               std::to_string(std::llround(share)) + " %); ";
  }
  r.detail += std::to_string(locked) + "/" + std::to_string(r.subjects) + " subjects locked, " +
              std::to_string(shared_.reinitializations.load()) + " re-initializations";
  // Legs swapped (or a lock on the wrong leg): see SubjectSlot::check_half_cycle_jump.
  if (const auto jumps = shared_.half_cycle_jumps.load()) {
    r.detail += ", " + std::to_string(jumps) + " half-cycle phase jumps (legs swapped?)";
  }
  if (const auto withheld = shared_.withheld.load()) {
    r.detail += ", " + std::to_string(withheld) + " states withheld before takeover (G32)";
  }
  if (const auto used = shared_.events_used.load()) r.detail += ", " + std::to_string(used) + " sensed events used";
  if (r.latency.p99_ns > shared_.period_ns) r.detail += "; p99 step latency above the period";
  status_->publish(r, shared_.reasons);
}

int EstimatorApp::run() {
  const auto status_ns = static_cast<std::int64_t>(config_.common.status_period_s * 1e9);
  std::int64_t next = runtime::mono_ns();
  std::int64_t next_status = next;
  watchdog_.start_monitor(config_.common.stall_timeout_s, "estimator");
  while (!ctx_.stop.stop_requested()) {
    next += shared_.period_ns;
    runtime::sleep_until_mono_ns(next);
    const std::int64_t now = runtime::mono_ns();
    if (now - next > 10 * shared_.period_ns) next = now;  // suspended: do not catch up
    watchdog_.begin(0, now);
    housekeeping(now);
    if (now >= next_status) {
      publish_status();
      next_status = now + status_ns;
    }
    watchdog_.end(0);
  }
  publish_status();
  account_events(true);
  return 0;
}

}  // namespace gaitcast::estimator

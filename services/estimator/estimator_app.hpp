#pragma once
/// @file estimator_app.hpp
/// @brief gaitcast-estimator: JointState in, one GaitState per estimator step out, for every
/// subject (or the shard's subjects), with a worker pool sized to the cores.
///
/// Threads: the DDS listener (hand-off only: subject lookup, inbox push, schedule), the
/// workers (SubjectSlot::drain), and one housekeeping thread (bridging ticks at the estimator
/// rate, forgetting silent subjects, ServiceStatus every status period).

#include <map>
#include <memory>
#include <shared_mutex>
#include <string>
#include <string_view>

#include <gaitcastPubSubTypes.h>

#include "svc/model_file.hpp"
#include "svc/service_main.hpp"
#include "runtime/stall_watchdog.hpp"
#include "svc/status_publisher.hpp"
#include "dds/reader.hpp"
#include "dds/writer.hpp"
#include "estimator/estimator_service_config.hpp"
#include "estimator/subject_slot.hpp"
#include "estimator/worker_pool.hpp"
#include "runtime/rate_limited_log.hpp"

namespace gaitcast::estimator {

class EstimatorApp {
 public:
  /// Loads the model and creates every DDS entity; throws runtime::ConfigError / dds::DdsError.
  EstimatorApp(const EstimatorServiceConfig& config, svc::ServiceContext& ctx);
  ~EstimatorApp();
  /// Runs until stop is requested. Returns the exit code.
  int run();

 private:
  void on_sample(msg::JointState&& sample);
  /// DDS listener thread: a sensed event to its subject's slot (never creates one).
  void on_event(msg::SensedGaitEvent&& sample);
  /// The sensed-event reader's refusals into the reasons; a log line per subject whose
  /// event outcomes changed since the last one (status thread); at the end (final_counts)
  /// one line for every subject that had any.
  void account_events(bool final_counts = false);
  std::shared_ptr<SubjectSlot> find_or_create(std::string_view id);
  void housekeeping(std::int64_t now_ns);
  void publish_status();

  const EstimatorServiceConfig& config_;
  svc::ServiceContext& ctx_;
  svc::LoadedModel model_;
  std::unique_ptr<Predictor> predictor_;
  SharedContext shared_;
  runtime::StallWatchdog watchdog_;  // slot 0: the main loop, 1..: the workers

  std::shared_mutex subjects_mutex_;
  std::map<std::string, std::shared_ptr<SubjectSlot>, std::less<>> subjects_;

  dds::ParticipantPtr participant_;
  std::unique_ptr<svc::StatusPublisher> status_;
  std::unique_ptr<dds::Topic<msg::GaitStatePubSubType>> state_topic_;
  std::unique_ptr<dds::Writer<msg::GaitStatePubSubType>> state_writer_;
  std::unique_ptr<dds::Topic<msg::GaitStatePubSubType>> monitor_topic_;    // G55
  std::unique_ptr<dds::Writer<msg::GaitStatePubSubType>> monitor_writer_;
  std::unique_ptr<WorkerPool> pool_;
  std::unique_ptr<dds::Topic<msg::JointStatePubSubType>> joint_topic_;
  std::unique_ptr<dds::Topic<msg::SensedGaitEventPubSubType>> event_topic_;
  std::unique_ptr<dds::Reader<msg::SensedGaitEventPubSubType>> event_reader_;
  std::unique_ptr<dds::Reader<msg::JointStatePubSubType>> joint_reader_;  // last: first deleted
  runtime::RateLimitedLog limit_log_, error_log_;
  std::uint64_t reader_out_of_bounds_ = 0, reader_malformed_ = 0, reader_rejected_ = 0;  // already added to reasons
  std::uint64_t internal_errors_seen_ = 0;
  std::uint64_t event_reader_malformed_ = 0;  // already added to reasons
  // G31: shed and stepped counts and the time at the last status, for the period's shed rate.
  std::uint64_t shed_seen_ = 0, steps_seen_ = 0;
  std::int64_t status_ns_ = 0;
};

}  // namespace gaitcast::estimator

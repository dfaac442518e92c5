#pragma once
/// @file prediction_app.hpp
/// @brief gaitcast-prediction: GaitState in, GaitEvents out for every state, and horizon
/// requests answered from each subject's latest state.
///
/// Threads: DDS listeners (hand-off into bounded queues only), one state thread (checks,
/// event prediction, GaitEvents, store update: per-subject order is arrival order), the
/// request workers (RequestHandler), and the main thread (ServiceStatus, forgetting subjects).

#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <gaitcastPubSubTypes.h>

#include "runtime/latency_stats.hpp"
#include "svc/model_file.hpp"
#include "svc/reject_reason.hpp"
#include "svc/service_main.hpp"
#include "runtime/stall_watchdog.hpp"
#include "svc/status_publisher.hpp"
#include "dds/request_reply.hpp"
#include "prediction/prediction_config.hpp"
#include "prediction/request_handler.hpp"
#include "prediction/subject_store.hpp"
#include "prediction/transit_delay.hpp"
#include "runtime/bounded_queue.hpp"
#include "runtime/monitor_decimator.hpp"
#include "runtime/rate_limited_log.hpp"

namespace gaitcast::prediction {

class PredictionApp {
 public:
  PredictionApp(const PredictionConfig& config, svc::ServiceContext& ctx);
  ~PredictionApp();
  int run();

 private:
  struct StateItem {
    msg::GaitState state;
    std::int64_t receipt_ns = 0;
    eprosima::fastrtps::rtps::GUID_t writer;
    std::int64_t queued_ns = 0;  // G34: transit beyond the usual, counted as age
  };
  using Replier = dds::Replier<msg::HorizonRequestPubSubType, msg::HorizonReplyPubSubType>;
  /// Per-subject bookkeeping of the state thread.
  struct Track {
    eprosima::fastrtps::rtps::GUID_t writer;
    std::uint64_t last_seq = 0;
    std::uint64_t last_joint_seq = 0;  // of the last state used, across writers (G32 item 4)
    std::uint64_t events_seq = 0;
    runtime::MonitorDecimator monitor{0.0};  // G55
  };

  /// Per-subject transit of the states (G34): from one writer, reset when another takes over.
  struct Transit {
    eprosima::fastrtps::rtps::GUID_t writer;
    TransitDelay delay;
  };

  void state_loop();
  std::int64_t queued_ns(const StateItem& item);
  void handle_state(StateItem& item);
  void request_loop(int watchdog_slot);
  void publish_status();

  const PredictionConfig& config_;
  svc::ServiceContext& ctx_;
  svc::LoadedModel model_;
  Predictor predictor_;
  SubjectStore store_;
  svc::ReasonCounters reasons_;
  runtime::LatencyStats latency_;
  runtime::StallWatchdog watchdog_;  // slot 0: main loop, 1: state thread, 2..: request workers
  runtime::RateLimitedLog mismatch_log_, reject_log_;
  runtime::BoundedQueue<StateItem> states_;
  runtime::BoundedQueue<Replier::Incoming> requests_;

  // State thread only.
  std::map<std::string, Track, std::less<>> tracks_;
  std::map<std::string, Transit, std::less<>> transit_;
  StateSnapshot scratch_;
  EventPrediction events_;
  msg::GaitEvents events_msg_;

  std::atomic<std::uint64_t> events_published_{0}, replies_published_{0}, bad_requests_{0}, publish_failures_{0};
  std::uint64_t reader_oob_ = 0, reader_malformed_ = 0, reader_rejected_ = 0;
  // G31: states older than max_age_s when their turn came (never turned into events), and
  // the dropped total at the last status (DEGRADED while it grows).
  std::atomic<std::uint64_t> stale_dropped_{0};
  std::uint64_t dropped_seen_ = 0;

  dds::ParticipantPtr participant_;
  std::unique_ptr<svc::StatusPublisher> status_;
  std::unique_ptr<dds::Topic<msg::GaitEventsPubSubType>> events_topic_;
  std::unique_ptr<dds::Writer<msg::GaitEventsPubSubType>> events_writer_;
  std::unique_ptr<dds::Topic<msg::GaitEventsPubSubType>> monitor_topic_;    // G55
  std::unique_ptr<dds::Writer<msg::GaitEventsPubSubType>> monitor_writer_;
  std::unique_ptr<dds::Topic<msg::HorizonRequestPubSubType>> request_topic_;
  std::unique_ptr<dds::Topic<msg::HorizonReplyPubSubType>> reply_topic_;
  std::unique_ptr<Replier> replier_;
  std::unique_ptr<dds::Topic<msg::GaitStatePubSubType>> state_topic_;
  std::unique_ptr<dds::Reader<msg::GaitStatePubSubType>> state_reader_;
  std::vector<std::thread> threads_;
};

}  // namespace gaitcast::prediction

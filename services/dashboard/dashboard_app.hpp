#pragma once
/// @file dashboard_app.hpp
/// @brief gaitcast-dashboard: reads gait_state, gait_events, sensed_events and service_status
/// for all subjects and serves them over HTTP (page, JSON, server-sent events).

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <gaitcast.h>
#include <gaitcastPubSubTypes.h>

#include "svc/service_main.hpp"
#include "dashboard/dashboard_config.hpp"
#include "dashboard/dashboard_store.hpp"
#include "dds/participant.hpp"
#include "dds/reader.hpp"
#include "dds/topic.hpp"

namespace httplib {
class Server;
}

namespace gaitcast::dashboard {

class DashboardApp {
 public:
  /// Throws ConfigError (model, chart.js, address) or dds::DdsError.
  DashboardApp(const DashboardConfig& config, svc::ServiceContext& ctx);
  ~DashboardApp();
  int run();

 private:
  void frame_loop();
  void setup_http();
  bool authorized(const std::string& query_token, const std::string& authorization) const;

  const DashboardConfig& config_;
  svc::ServiceContext& ctx_;
  std::unique_ptr<DashboardStore> store_;
  std::string chartjs_;

  dds::ParticipantPtr participant_;
  std::unique_ptr<dds::Topic<msg::GaitStatePubSubType>> state_topic_;
  std::unique_ptr<dds::Topic<msg::GaitEventsPubSubType>> events_topic_;
  std::unique_ptr<dds::Topic<msg::SensedGaitEventPubSubType>> sensed_topic_;
  std::unique_ptr<dds::Topic<msg::ServiceStatusPubSubType>> status_topic_;
  std::unique_ptr<dds::Reader<msg::GaitStatePubSubType>> state_reader_;
  std::unique_ptr<dds::Reader<msg::GaitEventsPubSubType>> events_reader_;
  std::unique_ptr<dds::Reader<msg::SensedGaitEventPubSubType>> sensed_reader_;
  std::unique_ptr<dds::Reader<msg::ServiceStatusPubSubType>> status_reader_;

  std::unique_ptr<httplib::Server> http_;
  int port_ = 0;
  std::thread http_thread_;
  std::thread frame_thread_;

  // The latest /events frame ("data: {...}\n\n"), built once per tick and shared, not copied,
  // by every connected client.
  std::mutex frame_mutex_;
  std::condition_variable frame_cv_;
  std::shared_ptr<const std::string> frame_;
  std::uint64_t frame_seq_ = 0;
  std::atomic<bool> stopping_{false};
  std::atomic<std::uint64_t> refused_{0};
  std::atomic<int> sse_clients_{0};
};

}  // namespace gaitcast::dashboard

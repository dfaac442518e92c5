#include "dashboard/dashboard_app.hpp"

#include <chrono>
#include <fstream>
#include <sstream>

#include <httplib.h>

#include "runtime/clock.hpp"
#include "svc/model_file.hpp"
#include "dashboard/dashboard_page.hpp"
#include "dds/topic_names.hpp"

namespace gaitcast::dashboard {

namespace {
std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Same length and bytes, without an early exit on the first difference.
bool equal_constant_time(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

void send_json(httplib::Response& res, const nlohmann::json& j, int status = 200) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(j.dump(), "application/json");
}
}  // namespace

DashboardApp::DashboardApp(const DashboardConfig& config, svc::ServiceContext& ctx) : config_(config), ctx_(ctx) {
  svc::LoadedModel model = svc::load_model_file(config.model, "dashboard.model");
  ctx_.log->info("model {} ({}): m = {}", config.model, model.id, model.model->modes());
  StoreLimits limits;
  limits.max_subjects = static_cast<std::size_t>(config.max_subjects);
  limits.subject_timeout_ns = static_cast<std::int64_t>(config.subject_timeout_s * 1e9);
  store_ = std::make_unique<DashboardStore>(std::move(model), PredictorConfig{}, limits);
  chartjs_ = read_file(config.chartjs);
  if (chartjs_.empty()) throw runtime::ConfigError("config key 'dashboard.chartjs': \"" + config.chartjs + "\" is empty");

  participant_ = dds::Participant::create(svc::participant_config(config.common, "gaitcast-dashboard"));
  // Each callback only copies the sample into the store under its mutex (reader.hpp's rule).
  // gait_state and gait_events with the sensor QoS (best effort, keep last), and no joint_state
  // reader: a viewer adds no repairs or extra sends to the services' chain (G53). By default
  // their decimated monitor copies, so the 100 Hz topics have no extra reader at all (G55).
  const bool monitor = config.topics == "monitor";
  state_topic_ = std::make_unique<dds::Topic<msg::GaitStatePubSubType>>(
      participant_, monitor ? dds::kGaitStateMonitorTopic : dds::kGaitStateTopic);
  state_reader_ = std::make_unique<dds::Reader<msg::GaitStatePubSubType>>(
      *state_topic_, dds::StreamKind::kSensor,
      [this](msg::GaitState&& s, const dds::fdds::SampleInfo&) { store_->add(std::move(s), runtime::mono_ns()); });
  events_topic_ = std::make_unique<dds::Topic<msg::GaitEventsPubSubType>>(
      participant_, monitor ? dds::kGaitEventsMonitorTopic : dds::kGaitEventsTopic);
  events_reader_ = std::make_unique<dds::Reader<msg::GaitEventsPubSubType>>(
      *events_topic_, dds::StreamKind::kSensor,
      [this](msg::GaitEvents&& e, const dds::fdds::SampleInfo&) { store_->add(e, runtime::mono_ns()); });
  sensed_topic_ = std::make_unique<dds::Topic<msg::SensedGaitEventPubSubType>>(participant_, dds::kSensedEventTopic);
  sensed_reader_ = std::make_unique<dds::Reader<msg::SensedGaitEventPubSubType>>(
      *sensed_topic_, dds::StreamKind::kEvent,
      [this](msg::SensedGaitEvent&& e, const dds::fdds::SampleInfo&) { store_->add(e, runtime::mono_ns()); });
  status_topic_ = std::make_unique<dds::Topic<msg::ServiceStatusPubSubType>>(participant_, dds::kServiceStatusTopic);
  status_reader_ = std::make_unique<dds::Reader<msg::ServiceStatusPubSubType>>(
      *status_topic_, dds::StreamKind::kStatus,
      [this](msg::ServiceStatus&& s, const dds::fdds::SampleInfo&) { store_->add(std::move(s), runtime::mono_ns()); });

  setup_http();
  port_ = config.port == 0 ? http_->bind_to_any_port(config.bind) : (http_->bind_to_port(config.bind, config.port) ? config.port : -1);
  if (port_ <= 0) {
    throw runtime::ConfigError("dashboard.bind/dashboard.port: cannot listen on " + config.bind + ":" +
                           std::to_string(config.port) + " (address in use or not local)");
  }
  const bool loopback = config.bind.rfind("127.", 0) == 0 || config.bind == "::1" || config.bind == "localhost";
  if (!loopback && config.token.empty()) {
    ctx_.log->warn("listening on {} without an access token: anyone who can reach this host sees every subject "
                   "(set --token or dashboard.token_file)", config.bind);
  }
  frame_thread_ = std::thread([this] { frame_loop(); });
  http_thread_ = std::thread([this] { http_->listen_after_bind(); });
  ctx_.log->info("serving http://{}:{}/ ({} Hz events, token {}); domain {}", config.bind, port_, config.update_hz,
                 config.token.empty() ? "off" : "required", config.common.domain_id);
}

DashboardApp::~DashboardApp() {
  stopping_ = true;
  frame_cv_.notify_all();
  if (http_) http_->stop();
  if (http_thread_.joinable()) http_thread_.join();
  if (frame_thread_.joinable()) frame_thread_.join();
  // Readers before the store their callbacks write to.
  state_reader_.reset();
  events_reader_.reset();
  sensed_reader_.reset();
  status_reader_.reset();
}

bool DashboardApp::authorized(const std::string& query_token, const std::string& authorization) const {
  if (config_.token.empty()) return true;
  if (equal_constant_time(query_token, config_.token)) return true;
  const std::string bearer = "Bearer ";
  return authorization.compare(0, bearer.size(), bearer) == 0 &&
         equal_constant_time(authorization.substr(bearer.size()), config_.token);
}

void DashboardApp::setup_http() {
  http_ = std::make_unique<httplib::Server>();
  // One worker per open /events stream plus the short requests.
  http_->new_task_queue = [] { return new httplib::ThreadPool(16); };
  http_->set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    if (req.method != "GET" && req.method != "HEAD") {  // read-only
      send_json(res, {{"error", "read-only: only GET"}}, 405);
      return httplib::Server::HandlerResponse::Handled;
    }
    // chart.js is Debian's public library, no data: the page's <script> tag loads it without the token.
    if (req.path != "/chart.js" && !authorized(req.get_param_value("token"), req.get_header_value("Authorization"))) {
      ++refused_;
      send_json(res, {{"error", "access token required (?token=... or Authorization: Bearer ...)"}}, 401);
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  http_->Get("/", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(kDashboardPage, "text/html; charset=utf-8");
  });
  http_->Get("/chart.js", [this](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "max-age=3600");
    res.set_content(chartjs_, "application/javascript");
  });
  http_->Get("/api/subjects", [this](const httplib::Request&, httplib::Response& res) {
    send_json(res, store_->subjects(runtime::mono_ns()));
  });
  http_->Get(R"(/api/subject/([^/]+))", [this](const httplib::Request& req, httplib::Response& res) {
    const nlohmann::json j = store_->subject(req.matches[1].str(), runtime::mono_ns());
    if (j.is_null()) {
      send_json(res, {{"error", "unknown subject"}, {"subject", req.matches[1].str()}}, 404);
    } else {
      send_json(res, j);
    }
  });
  http_->Get("/api/services", [this](const httplib::Request&, httplib::Response& res) {
    send_json(res, {{"services", store_->services(runtime::mono_ns())}, {"refused_requests", refused_.load()},
                    {"events_clients", sse_clients_.load()}});
  });
  http_->Get("/events", [this](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    res.set_header("Connection", "close");  // the body ends when the connection does
    auto seen = std::make_shared<std::uint64_t>(0);
    ++sse_clients_;
    // Without a length, not chunked: the stream is the body until the connection closes, and
    // httplib writes each frame from the shared buffer; chunking copies it into every chunk (G54).
    res.set_content_provider(
        "text/event-stream",
        [this, seen](std::size_t, httplib::DataSink& sink) {
          std::shared_ptr<const std::string> out;
          {
            std::unique_lock<std::mutex> lock(frame_mutex_);
            // A frame newer than the last one sent, or stop; the timeout bounds a stalled producer.
            frame_cv_.wait_for(lock, std::chrono::seconds(1), [&] { return stopping_ || frame_seq_ != *seen; });
            if (stopping_) return false;
            if (frame_seq_ == *seen || !frame_) return true;
            *seen = frame_seq_;
            out = frame_;
          }
          return sink.write(out->data(), out->size());
        },
        [this](bool) { --sse_clients_; });
  });
  http_->set_error_handler([](const httplib::Request&, httplib::Response& res) {
    if (res.body.empty()) send_json(res, {{"error", "not found"}}, res.status);
  });
}

void DashboardApp::frame_loop() {
  const auto period_ns = static_cast<std::int64_t>(1e9 / config_.update_hz);
  std::int64_t next = runtime::mono_ns();
  while (!stopping_) {
    // No /events client: no frame (the JSON and predictions are most of the dashboard's CPU).
    std::shared_ptr<std::string> frame;
    if (sse_clients_.load() > 0) {
      frame = std::make_shared<std::string>("data: ");
      *frame += store_->everything(runtime::mono_ns()).dump();
      *frame += "\n\n";
    }
    {
      std::lock_guard<std::mutex> lock(frame_mutex_);
      frame_ = std::move(frame);
      ++frame_seq_;
    }
    frame_cv_.notify_all();
    next += period_ns;
    const std::int64_t now = runtime::mono_ns();
    if (next < now) next = now;  // behind (slow JSON): no burst to catch up
    std::unique_lock<std::mutex> lock(frame_mutex_);
    frame_cv_.wait_for(lock, std::chrono::nanoseconds(next - now), [&] { return stopping_.load(); });
  }
}

int DashboardApp::run() {
  while (!ctx_.stop.wait_for(std::chrono::seconds(5))) {
    const nlohmann::json s = store_->subjects(runtime::mono_ns());
    ctx_.log->debug("{} subject(s), {} /events client(s), {} request(s) refused", s["count"].get<int>(),
                    sse_clients_.load(), refused_.load());
  }
  return 0;
}

}  // namespace gaitcast::dashboard

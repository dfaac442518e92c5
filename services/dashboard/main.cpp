// gaitcast-dashboard: the live view in the browser (docs/deployment.md, "Live view").
#include "svc/service_main.hpp"
#include "dashboard/dashboard_app.hpp"

int main(int argc, char** argv) {
  gaitcast::dashboard::DashboardConfig config;
  config.token = gaitcast::dashboard::take_token(argc, argv);  // before anything logs argv
  gaitcast::svc::ServiceDefinition def;
  def.name = "gaitcast-dashboard";
  def.description =
      "Serves a read-only live view of every subject over HTTP: a page (Chart.js from Debian's libjs-chart.js), "
      "/api/subjects, /api/subject/<id>, /api/services (JSON) and /events (server-sent events). Reads "
      "gaitcast/gait_state, gait_events, sensed_events and service_status; measured and predicted angles come "
      "from each GaitState and the model file (--model), as the prediction service computes them. "
      "--token T (or $GAITCAST_DASHBOARD_TOKEN, or dashboard.token_file): requests without it get 401.";
  def.declare = [&](gaitcast::runtime::ConfigSchema& s) { gaitcast::dashboard::add_keys(s, config); };
  def.shortcuts = {
      {"--model", "dashboard.model", "Gait model file (the services')"},
      {"--bind", "dashboard.bind", "HTTP address (default 127.0.0.1)"},
      {"--port", "dashboard.port", "HTTP port (0 = any free port)"},
      {"--domain", "dds.domain_id", "DDS domain id"},
      {"--log-level", "log.level", "Log level"},
  };
  def.validate = [&] { gaitcast::dashboard::validate(config); };
  def.run = [&](gaitcast::svc::ServiceContext& ctx) {
    gaitcast::dashboard::DashboardApp app(config, ctx);
    return app.run();
  };
  return gaitcast::svc::service_main(argc, argv, def, config.common);
}

#include "dashboard/dashboard_config.hpp"

#include <cstdlib>
#include <fstream>

namespace gaitcast::dashboard {

void add_keys(runtime::ConfigSchema& s, DashboardConfig& c) {
  s.add_string("dashboard.model", &c.model, runtime::StringRule{},
               "Gait model file, the services' own: predicted angles are computed from each GaitState; required");
  s.add_string("dashboard.bind", &c.bind, runtime::StringRule{}, "HTTP address to listen on (loopback unless set)");
  s.add_int("dashboard.port", &c.port, 0, 65535, "port", "HTTP port; 0 = any free port (logged)");
  s.add_string("dashboard.token_file", &c.token_file, runtime::StringRule{},
               "File holding the access token (first line); when a token is set every request needs ?token=T "
               "or 'Authorization: Bearer T' (else 401). Also --token T or $GAITCAST_DASHBOARD_TOKEN");
  s.add_string("dashboard.chartjs", &c.chartjs, runtime::StringRule{}, "Chart.js file served to the page (Debian libjs-chart.js)");
  s.add_double("dashboard.update_hz", &c.update_hz, 10.0, 60.0, "Hz", "Server-sent event rate of /events");
  s.add_double("dashboard.subject_timeout_s", &c.subject_timeout_s, 1.0, 86400.0, "s",
               "Forget a subject after this long without any sample");
  runtime::StringRule topics;
  topics.choices = {"monitor", "full"};
  s.add_string("dashboard.topics", &c.topics, topics,
               "monitor: the services' decimated gaitcast/monitor/gait_state and gait_events (G55, no extra reader on the "
               "100 Hz topics); full: gait_state and gait_events themselves");
  s.add_int("dashboard.max_subjects", &c.max_subjects, 1, 1024, "subjects", "Subjects shown at once (more are counted, not shown)");
}

std::string take_token(int& argc, char** argv) {
  std::string token;
  bool found = false;
  int out = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--token" && i + 1 < argc) {
      token = argv[++i];
      found = true;
    } else if (a.rfind("--token=", 0) == 0) {
      token = a.substr(8);
      found = true;
    } else {
      argv[out++] = argv[i];
    }
  }
  argc = out;
  argv[argc] = nullptr;
  if (!found) {
    const char* env = std::getenv("GAITCAST_DASHBOARD_TOKEN");
    if (env != nullptr) token = env;
  }
  return token;
}

void validate(DashboardConfig& c) {
  if (!c.token_file.empty()) {
    std::ifstream in(c.token_file);
    if (!in || !std::getline(in, c.token) || c.token.empty()) {
      throw runtime::ConfigError("config key 'dashboard.token_file' = \"" + c.token_file + "\": no token in it");
    }
  }
  if (c.model.empty()) throw runtime::ConfigError("config key 'dashboard.model' is required (the services' model file)");
  if (!std::ifstream(c.chartjs)) {
    throw runtime::ConfigError("config key 'dashboard.chartjs' = \"" + c.chartjs +
                           "\" cannot be read (apt install libjs-chart.js)");
  }
}

}  // namespace gaitcast::dashboard

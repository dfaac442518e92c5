#pragma once
/// @file dashboard_config.hpp
/// @brief Settings of gaitcast-dashboard (keys dashboard.*; the common dds.*/log.* keys too).

#include <string>

#include "runtime/config_schema.hpp"
#include "svc/service_config.hpp"

namespace gaitcast::dashboard {

struct DashboardConfig {
  svc::CommonConfig common;
  std::string model;                 ///< the services' gait model: predictions are computed here
  std::string bind = "127.0.0.1";    ///< HTTP address; loopback unless configured
  int port = 8090;                   ///< 0: any free port (logged)
  /// "" = no token; else required as ?token= or Bearer. Never a config key (the effective
  /// configuration is logged): from --token, $GAITCAST_DASHBOARD_TOKEN or dashboard.token_file.
  std::string token;
  std::string token_file;
  std::string chartjs = "/usr/share/javascript/chart.js/chart.min.js";  ///< Debian's libjs-chart.js
  double update_hz = 15.0;           ///< server-sent event rate
  double subject_timeout_s = 10.0;   ///< forget a subject after this long without any sample
  int max_subjects = 64;
  /// G55: "monitor" reads the services' decimated gaitcast/monitor/* topics, "full" the 100 Hz ones.
  std::string topics = "monitor";
};

void add_keys(runtime::ConfigSchema& s, DashboardConfig& c);
/// Throws ConfigError naming the key. Reads the token file into c.token.
void validate(DashboardConfig& c);

/// Removes "--token T" / "--token=T" from argv (so the token is never logged) and returns T;
/// else $GAITCAST_DASHBOARD_TOKEN, else "".
std::string take_token(int& argc, char** argv);

}  // namespace gaitcast::dashboard

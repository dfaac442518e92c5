#pragma once
/// @file service_main.hpp
/// @brief The shared main() of the three services: command line + config file -> validated
/// settings -> logging (Fast DDS's log routed into spdlog) -> stale /dev/shm cleanup ->
/// SIGINT/SIGTERM handling -> the service's run function, which returns once stop is
/// requested, after deleting its DDS entities.
///
/// Exit codes: 0 clean stop, 1 runtime failure (e.g. a DDS entity could not be created),
/// 2 bad command line or configuration (the message names the key).

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "runtime/config_schema.hpp"
#include "svc/service_config.hpp"
#include "runtime/stop_signal.hpp"

namespace gaitcast::svc {

struct ServiceContext {
  std::shared_ptr<spdlog::logger> log;
  runtime::StopSignal& stop;
};

/// A command-line shortcut for one key, e.g. --model PATH for estimator.model.
struct Shortcut {
  std::string flag;  ///< "--model"
  std::string key;   ///< "estimator.model"
  std::string help;
  bool list = false;  ///< takes several values (for list keys)
};

struct ServiceDefinition {
  std::string name;         ///< executable and logger name, e.g. "gaitcast-estimator"
  std::string description;  ///< one paragraph for --help
  /// Adds the service's own keys (the common ones are added before).
  std::function<void(runtime::ConfigSchema&)> declare;
  std::vector<Shortcut> shortcuts;
  /// Checks across keys after loading; throws runtime::ConfigError naming the key.
  std::function<void()> validate;
  /// Runs until ctx.stop is requested; returns the exit code. May throw.
  std::function<int(ServiceContext&)> run;
};

int service_main(int argc, char** argv, const ServiceDefinition& def, CommonConfig& common);

}  // namespace gaitcast::svc

#include "svc/service_main.hpp"

#include <cstdio>
#include <exception>
#include <map>

#include <CLI/CLI.hpp>

#include "dds/participant.hpp"
#include "runtime/fastdds_log.hpp"
#include "runtime/file_security.hpp"
#include "runtime/logging.hpp"
#include "runtime/stall_watchdog.hpp"
#include "runtime/shm_cleanup.hpp"

namespace gaitcast::svc {

namespace {

int config_failure(const std::string& name, const std::string& what) {
  std::fprintf(stderr, "%s: configuration error: %s\n", name.c_str(), what.c_str());
  return 2;
}

}  // namespace

int service_main(int argc, char** argv, const ServiceDefinition& def, CommonConfig& common) {
  runtime::ConfigSchema schema;
  try {
    add_common_keys(schema, common);
    def.declare(schema);
  } catch (const std::exception& e) {  // a bug in the key table
    std::fprintf(stderr, "%s: internal error: %s\n", def.name.c_str(), e.what());
    return 1;
  }

  CLI::App app{def.description, def.name};
  app.footer(schema.help_text() +
             "\nPrecedence: defaults < environment < --config file < shortcuts < --set.");
  std::string config_file;
  std::vector<std::string> sets;
  bool print_config = false;
  app.add_option("--config,-c", config_file, "JSON configuration file")->check(CLI::ExistingFile);
  app.add_option("--set", sets, "Override one key: KEY=VALUE (repeatable)");
  app.add_flag("--print-config", print_config, "Print the effective configuration as JSON and exit");
  std::map<std::string, std::vector<std::string>> shortcut_values;
  for (const Shortcut& s : def.shortcuts) {
    auto* opt = app.add_option(s.flag, shortcut_values[s.key], s.help + " (= --set " + s.key + "=...)");
    if (!s.list) opt->expected(1);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  try {
    apply_common_environment(schema);
    if (!config_file.empty()) {
      // Refuse a config file others could have written (world-writable, or as root not owned
      // by root/the service user): docs/reliability.md "Security checks". The
      // checked descriptor is the one read, so the file cannot be swapped in between.
      std::string text;
      try {
        text = runtime::read_trusted_file(config_file, "config file", runtime::file_trust_for_process());
      } catch (const runtime::FileSecurityError& e) {
        throw runtime::ConfigError(std::string(e.what()) + " [" + e.reason() + "]");
      }
      schema.apply_file_text(text, config_file);
    }
    for (const Shortcut& s : def.shortcuts) {
      const auto& values = shortcut_values[s.key];
      if (values.empty()) continue;
      std::string joined;
      for (const auto& v : values) joined += (joined.empty() ? "" : ",") + v;
      schema.apply_value(s.key, joined, s.flag);
    }
    for (const auto& assignment : sets) schema.apply_override(assignment);
    if (def.validate) def.validate();
  } catch (const runtime::ConfigError& e) {
    return config_failure(def.name, e.what());
  }
  if (print_config) {
    std::printf("%s\n", schema.effective_json().c_str());
    return 0;
  }

  auto log = runtime::setup_logging(def.name, *runtime::parse_log_level(common.log_level));
  runtime::route_fastdds_log_to(log);
  log->info("starting; effective configuration: {}", schema.effective_json());
  int code = 1;
  try {
    if (common.shm_cleanup) {
      const auto report = runtime::clean_stale_fastdds_shm();
      if (report.stale_sets > 0 || report.errors > 0) {
        log->warn("removed {} stale Fast DDS shared-memory file set(s) ({} files) of dead processes; {} errors",
                  report.stale_sets, report.removed.size(), report.errors);
      }
    }
    runtime::StopSignal stop;
    const double shutdown_timeout = common.shutdown_timeout_s;
    stop.on_stop([shutdown_timeout] { runtime::arm_shutdown_watchdog(shutdown_timeout); });
    ServiceContext ctx{log, stop};
    code = def.run(ctx);
    log->info("stopped (signal {})", stop.signal_number());
  } catch (const runtime::ConfigError& e) {
    log->critical("configuration error: {}", e.what());
    code = 2;
  } catch (const std::exception& e) {
    log->critical("fatal: {}", e.what());
    code = 1;
  }
  runtime::shutdown_fastdds_log();
  log->flush();
  return code;
}

}  // namespace gaitcast::svc

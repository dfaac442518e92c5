#include "runtime/logging.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

namespace gaitcast::runtime {

std::optional<spdlog::level::level_enum> parse_log_level(std::string_view text) {
  // spdlog::level::from_str maps unknown names to "off", which would hide a typo.
  static constexpr std::pair<std::string_view, spdlog::level::level_enum> kLevels[] = {
      {"trace", spdlog::level::trace}, {"debug", spdlog::level::debug},
      {"info", spdlog::level::info},   {"warn", spdlog::level::warn},
      {"error", spdlog::level::err},   {"critical", spdlog::level::critical},
      {"off", spdlog::level::off},
  };
  for (const auto& [name, level] : kLevels) {
    if (text == name) return level;
  }
  return std::nullopt;
}

std::shared_ptr<spdlog::logger> setup_logging(const std::string& name,
                                              spdlog::level::level_enum level) {
  spdlog::drop(name);
  auto logger = spdlog::stderr_color_mt(name);
  logger->set_pattern("%Y-%m-%d %H:%M:%S.%e %^%-5l%$ [%n] %v");
  logger->set_level(level);
  // Warnings and worse reach the terminal (or journald) at once, even if the process dies.
  logger->flush_on(spdlog::level::warn);
  spdlog::set_default_logger(logger);
  return logger;
}

}  // namespace gaitcast::runtime

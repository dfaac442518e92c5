#pragma once
/// @file logging.hpp
/// @brief The services' spdlog logger: one named logger on stderr, level from configuration.

#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include <spdlog/spdlog.h>

namespace gaitcast::runtime {

/// "trace", "debug", "info", "warn", "error", "critical", "off" (case-sensitive, as spdlog).
std::optional<spdlog::level::level_enum> parse_log_level(std::string_view text);

/// Creates (or replaces) the logger `name` writing to stderr with a timestamp, the level and
/// the logger name; makes it spdlog's default logger. stdout stays free for program output.
std::shared_ptr<spdlog::logger> setup_logging(const std::string& name,
                                              spdlog::level::level_enum level);

}  // namespace gaitcast::runtime

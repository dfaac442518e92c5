#pragma once
/// @file fastdds_log.hpp
/// @brief Routes Fast DDS's own log (by default coloured text on stdout) into the application.
///
/// Fast DDS calls the consumer from its logging thread, asynchronously: call
/// shutdown_fastdds_log() before leaving main() so queued entries are not lost and the
/// consumer (which may hold a logger) is gone before static destruction.

#include <functional>
#include <memory>
#include <string_view>

#include <spdlog/spdlog.h>

namespace gaitcast::runtime {

enum class FastddsLogLevel { kError, kWarning, kInfo };

/// Receives one Fast DDS log entry. Must not throw (exceptions are swallowed).
using FastddsLogCallback =
    std::function<void(FastddsLogLevel level, std::string_view category, std::string_view message)>;

/// Removes Fast DDS's consumers (including the stdout one) and registers `callback`; entries
/// less severe than `verbosity` are filtered out by Fast DDS itself. Info entries exist only
/// in Fast DDS builds with info logging compiled in (Debian's is not).
void route_fastdds_log(FastddsLogCallback callback,
                       FastddsLogLevel verbosity = FastddsLogLevel::kWarning);

/// route_fastdds_log into `logger` (error -> err, warning -> warn, info -> debug) with the
/// category as prefix; the verbosity follows the logger's level.
void route_fastdds_log_to(std::shared_ptr<spdlog::logger> logger);

/// Waits for queued entries, stops Fast DDS's logging thread and removes the consumer.
void shutdown_fastdds_log();

/// Back to Fast DDS's defaults (stdout consumer, error verbosity). For tests.
void reset_fastdds_log();

}  // namespace gaitcast::runtime

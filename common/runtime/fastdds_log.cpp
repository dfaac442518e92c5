#include "runtime/fastdds_log.hpp"

#include <fastdds/dds/log/Log.hpp>

namespace gaitcast::runtime {

namespace {

using eprosima::fastdds::dds::Log;

class CallbackConsumer : public eprosima::fastdds::dds::LogConsumer {
 public:
  explicit CallbackConsumer(FastddsLogCallback callback) : callback_(std::move(callback)) {}

  void Consume(const Log::Entry& entry) override {
    const FastddsLogLevel level = entry.kind == Log::Error     ? FastddsLogLevel::kError
                                  : entry.kind == Log::Warning ? FastddsLogLevel::kWarning
                                                               : FastddsLogLevel::kInfo;
    const char* category = entry.context.category != nullptr ? entry.context.category : "";
    try {
      callback_(level, category, entry.message);
    } catch (...) {  // never into Fast DDS's logging thread
    }
  }

 private:
  FastddsLogCallback callback_;
};

Log::Kind to_kind(FastddsLogLevel level) {
  switch (level) {
    case FastddsLogLevel::kError: return Log::Error;
    case FastddsLogLevel::kWarning: return Log::Warning;
    case FastddsLogLevel::kInfo: return Log::Info;
  }
  return Log::Warning;
}

}  // namespace

void route_fastdds_log(FastddsLogCallback callback, FastddsLogLevel verbosity) {
  Log::ClearConsumers();
  Log::RegisterConsumer(std::make_unique<CallbackConsumer>(std::move(callback)));
  Log::SetVerbosity(to_kind(verbosity));
}

void route_fastdds_log_to(std::shared_ptr<spdlog::logger> logger) {
  const auto threshold = logger->level();
  const FastddsLogLevel verbosity = threshold <= spdlog::level::debug ? FastddsLogLevel::kInfo
                                    : threshold <= spdlog::level::warn ? FastddsLogLevel::kWarning
                                                                       : FastddsLogLevel::kError;
  route_fastdds_log(
      [logger = std::move(logger)](FastddsLogLevel level, std::string_view category,
                                   std::string_view message) {
        const auto spd_level = level == FastddsLogLevel::kError     ? spdlog::level::err
                               : level == FastddsLogLevel::kWarning ? spdlog::level::warn
                                                                    : spdlog::level::debug;
        logger->log(spd_level, "fastdds {}: {}", category, message);
      },
      verbosity);
}

void shutdown_fastdds_log() {
  Log::Flush();
  Log::KillThread();
  Log::ClearConsumers();
}

void reset_fastdds_log() { Log::Reset(); }

}  // namespace gaitcast::runtime

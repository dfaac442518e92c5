// libFuzzer target: the services' configuration loading, as service_main() does it: the
// common keys plus one service's keys ((byte 0 & 127) % 3: estimator, prediction, encoder-bridge), then
// either a config file (the rest of the input, read by ConfigSchema::apply_file) or, when
// byte 0 >= 128, command-line overrides (one KEY=VALUE per line, ConfigSchema::apply_override),
// then the service's cross-key validate(). service_main() turns runtime::ConfigError into exit
// code 2 with the message; any other exception escapes it, so anything else is a bug here.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "runtime/config_schema.hpp"
#include "svc/service_config.hpp"
#include "encoder_bridge/bridge_config.hpp"
#include "estimator/estimator_service_config.hpp"
#include "fuzz_support.hpp"
#include "prediction/prediction_config.hpp"

namespace {

using namespace gaitcast;

// The input as a file apply_file() can open, without touching the disk.
std::string as_file(std::string_view text) {
  static const int fd = memfd_create("gaitcast-fuzz-config", 0);
  GAITCAST_FUZZ_CHECK(fd >= 0, "memfd_create");
  GAITCAST_FUZZ_CHECK(ftruncate(fd, 0) == 0, "ftruncate");
  GAITCAST_FUZZ_CHECK(pwrite(fd, text.data(), text.size(), 0) == static_cast<ssize_t>(text.size()), "pwrite");
  return "/proc/self/fd/" + std::to_string(fd);
}

void apply(runtime::ConfigSchema& schema, bool overrides, std::string_view text) {
  if (!overrides) {
    schema.apply_file(as_file(text));
    return;
  }
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t nl = text.find('\n', start);
    const std::size_t end = nl == std::string_view::npos ? text.size() : nl;
    schema.apply_override(std::string(text.substr(start, end - start)));
    if (nl == std::string_view::npos) break;
    start = nl + 1;
  }
}

void load(int service, bool overrides, std::string_view text) {
  runtime::ConfigSchema schema;
  switch (service) {
    case 0: {
      estimator::EstimatorServiceConfig c;
      svc::add_common_keys(schema, c.common);
      estimator::add_keys(schema, c);
      apply(schema, overrides, text);
      estimator::validate(c);
      (void)estimator::shard_filter(c);
      (void)svc::participant_config(c.common, "fuzz");
      (void)schema.effective_json();  // while c, which the schema points into, lives
      break;
    }
    case 1: {
      prediction::PredictionConfig c;
      svc::add_common_keys(schema, c.common);
      prediction::add_keys(schema, c);
      apply(schema, overrides, text);
      prediction::validate(c);
      (void)prediction::predictor_config(c);  // parses the event rule, as the app does
      (void)schema.effective_json();
      break;
    }
    default: {
      bridge::BridgeConfig c;
      svc::add_common_keys(schema, c.common);
      bridge::add_keys(schema, c);
      apply(schema, overrides, text);
      bridge::validate(c);
      (void)bridge::synthetic_ids(c);
      (void)schema.effective_json();
      break;
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    load((data[0] & 0x7f) % 3, data[0] >= 128, text);
    fuzz::note("configuration accepted");
  } catch (const runtime::ConfigError& e) {
    GAITCAST_FUZZ_CHECK(*e.what() != '\0', "empty configuration error");
    fuzz::note(e.what());
    return 0;
  }
  return 0;
}

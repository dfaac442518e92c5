#include "svc/model_file.hpp"

#include "runtime/config_schema.hpp"
#include "data/sha256.hpp"
#include "model/model_io.hpp"
#include "runtime/file_security.hpp"

namespace gaitcast::svc {

LoadedModel load_model_file(const std::string& path, const std::string& key) {
  if (path.empty()) throw runtime::ConfigError("config key '" + key + "' is required (a model file from `gaitcast train`)");
  // A model others could have written is refused (world-writable, or as root not owned by
  // root/the service user): docs/reliability.md "Security checks". The bytes
  // parsed are those of the descriptor that was checked.
  std::string text;
  try {
    text = runtime::read_trusted_file(path, "model file", runtime::file_trust_for_process());
  } catch (const runtime::FileSecurityError& e) {
    if (e.reason() == "not_found" || e.reason() == "unreadable") {
      throw runtime::ConfigError("config key '" + key + "' = \"" + path + "\": cannot read the file: " + e.what());
    }
    throw runtime::ConfigError("config key '" + key + "' = \"" + path + "\": " + e.what() + " [" + e.reason() + "]");
  }
  LoadedModel out;
  try {
    out.model = std::make_shared<const GaitModel>(model_from_json(text, path));
  } catch (const std::exception& e) {
    throw runtime::ConfigError("config key '" + key + "' = \"" + path + "\": not a valid model: " + e.what());
  }
  out.id = "sha256:" + sha256_hex(text).substr(0, 32);
  return out;
}

}  // namespace gaitcast::svc

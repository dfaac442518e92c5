#include "common/model_file.hpp"

#include <fstream>
#include <sstream>

#include "common/config_schema.hpp"
#include "data/sha256.hpp"
#include "gait/model_io.hpp"

namespace gaitcast::svc {

LoadedModel load_model_file(const std::string& path, const std::string& key) {
  if (path.empty()) throw ConfigError("config key '" + key + "' is required (a model file from `gaitcast train`)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError("config key '" + key + "' = \"" + path + "\": cannot read the file");
  std::stringstream text;
  text << in.rdbuf();
  LoadedModel out;
  try {
    out.model = std::make_shared<const GaitModel>(model_from_json(text.str(), path));
  } catch (const std::exception& e) {
    throw ConfigError("config key '" + key + "' = \"" + path + "\": not a valid model: " + e.what());
  }
  out.id = "sha256:" + sha256_hex(text.str()).substr(0, 32);
  return out;
}

}  // namespace gaitcast::svc

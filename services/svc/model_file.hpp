#pragma once
/// @file model_file.hpp
/// @brief Loads the gait model a service runs with, and the id both services compare.

#include <memory>
#include <string>

#include "model/gait_model.hpp"

namespace gaitcast::svc {

struct LoadedModel {
  std::shared_ptr<const GaitModel> model;
  /// "sha256:<first 32 hex digits of the file's SHA-256>": equal files give equal ids
  /// whatever their path, so the estimator and the prediction service (possibly on different
  /// hosts) can check they use the same model (GaitState.model_id).
  std::string id;
};

/// Throws runtime::ConfigError naming `key` when the file is missing or invalid.
LoadedModel load_model_file(const std::string& path, const std::string& key);

}  // namespace gaitcast::svc

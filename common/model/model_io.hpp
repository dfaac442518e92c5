#pragma once
/// @file model_io.hpp
/// @brief Versioned JSON model files. Loading validates the format tag, the schema version,
/// every dimension and every number's finiteness before anything is constructed: a truncated
/// or edited file gives a ModelFormatError naming the file and the JSON path, never a
/// half-loaded model.

#include <stdexcept>
#include <string>

#include "model/gait_model.hpp"

namespace gaitcast {

constexpr const char* kModelFormatTag = "gaitcast-gait-model";
constexpr int kModelSchemaVersion = 1;

class ModelFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Serializes to a JSON string (pretty-printed, doubles round-trip exactly).
std::string model_to_json(const GaitModel& model);
/// Parses and validates; `source` names the origin in error messages.
GaitModel model_from_json(const std::string& text, const std::string& source = "<string>");

/// Writes atomically (temp file + rename) so a crash never leaves a truncated model behind.
void save_model(const GaitModel& model, const std::string& path);
GaitModel load_model(const std::string& path);

}  // namespace gaitcast

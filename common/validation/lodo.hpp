#pragma once
/// @file lodo.hpp
/// @brief Leave one data set out: for each data set (one folder, one lab), a model trained on
/// all the other data sets given is run over it as a fixed model. This is how the system meets
/// a new lab: people, equipment and event definitions it was never trained on. Each held-out
/// set is reported on its own (never pooled).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "validation/validation.hpp"

namespace gaitcast::validation {

struct NamedDataset {
  std::string name;  ///< the folder's name, e.g. "cmu-walk"
  Dataset data;
};

struct LodoFold {
  std::string held_out;
  std::vector<std::string> trained_on;  ///< names of the other data sets
  ValidationResult result;              ///< fixed-model run of the fold's model on the held-out set
};

/// Throws std::invalid_argument with fewer than two data sets or repeated names, and whatever
/// training throws for a fold without usable strides.
std::vector<LodoFold> run_lodo(const std::vector<NamedDataset>& sets, const ValidationConfig& cfg);

/// {"protocol": "lodo", "data_sets": {name: metrics_json of that set + "trained_on"}}.
nlohmann::json lodo_json(const std::vector<LodoFold>& folds);
std::string lodo_markdown(const nlohmann::json& lodo);
/// OUTDIR/<set>/ (each set's full outputs), OUTDIR/metrics.json and OUTDIR/report.md.
void write_lodo_outputs(const std::vector<LodoFold>& folds, const std::string& dir);

}  // namespace gaitcast::validation

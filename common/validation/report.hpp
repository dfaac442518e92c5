#pragma once
/// @file report.hpp
/// @brief Writers for a validation run: OUTDIR/metrics.json (the shape plus extra keys),
/// OUTDIR/report.md (tables in the paper's layout beside the paper's numbers) and the CSV files
/// the figure script reads (trajectory.csv, event_errors.csv, event_summary.csv, ratios.csv,
/// instants.csv, fig4_snapshots.csv, trials.csv).

#include <nlohmann/json.hpp>
#include <string>

#include "validation/validation.hpp"

namespace gaitcast::validation {

/// The metrics as JSON. NaN (an empty cell) is written as null. Events a data set lacks are
/// absent, not zero.
nlohmann::json metrics_json(const ValidationResult& res);
/// Markdown report built from metrics_json() (so both always agree).
std::string report_markdown(const ValidationResult& res, const nlohmann::json& metrics);
/// The CSV files, into `dir` (which must exist).
void write_csvs(const ValidationResult& res, const std::string& dir);
/// Creates `dir` if needed and writes metrics.json, report.md and the CSVs. Throws
/// std::runtime_error on I/O failure.
void write_outputs(const ValidationResult& res, const std::string& dir);

}  // namespace gaitcast::validation

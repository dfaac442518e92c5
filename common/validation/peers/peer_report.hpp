#pragma once
/// @file peer_report.hpp
/// @brief The peers in a validation's outputs: `peers` in metrics.json, a table of gaitcast
/// vs each peer in report.md and peers.csv (docs/validation.md, "Peer baselines").

#include <nlohmann/json.hpp>
#include <string>

#include "validation/validation.hpp"

namespace gaitcast::validation {

/// metrics.json `peers`: per peer name, events.<E>.{n, median_ms, q25_ms, q75_ms, iqr_ms,
/// outliers_over_1s}, phase_rmse_pct, instant counts and the ratios gaitcast / peer; plus the
/// per-fold fits. `rule`: gaitcast's reported rule.
nlohmann::json peers_json(const ValidationResult& res, int rule);
/// report.md section built from metrics.json's `peers` (empty when absent).
std::string peers_markdown(const nlohmann::json& metrics);
/// OUTDIR/peers.csv: one row per method and event, gaitcast and the mean-only baseline included.
void write_peers_csv(const ValidationResult& res, const std::string& dir);

}  // namespace gaitcast::validation

// Leave one data set out: OUTDIR/<set>/ holds each held-out set's full report (write_outputs);
// OUTDIR/metrics.json and report.md put the sets side by side, never pooled.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "validation/lodo.hpp"
#include "validation/report.hpp"
#include "validation/report_format.hpp"

namespace gaitcast::validation {

namespace {
std::string cell(const nlohmann::json& v, const char* fmt) { return format_number(v, fmt); }
}  // namespace

nlohmann::json lodo_json(const std::vector<LodoFold>& folds) {
  nlohmann::json j;
  j["protocol"] = "lodo";
  nlohmann::json sets = nlohmann::json::object();
  for (const LodoFold& f : folds) {
    nlohmann::json m = metrics_json(f.result);
    m["trained_on"] = f.trained_on;
    sets[f.held_out] = std::move(m);
  }
  j["data_sets"] = std::move(sets);
  return j;
}

std::string lodo_markdown(const nlohmann::json& j) {
  std::ostringstream md;
  md << "# Leave one data set out\n\nEach row: a model trained on the other data sets, run over the held-out set "
        "(its full report is in the folder of that name). Events 0.2 s ahead, ms (median [IQR], > 1 s count).\n\n"
        "| held out | trained on | trials | instants | phase RMSE % | IC | FF | HO | TO | coverage angle / velocity / events |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n";
  for (auto it = j["data_sets"].begin(); it != j["data_sets"].end(); ++it) {
    const auto& m = it.value();
    std::string trained;
    for (const auto& n : m["trained_on"]) trained += (trained.empty() ? "" : ", ") + n.get<std::string>();
    md << "| " << it.key() << " | " << trained << " | " << m["trials"] << " | " << m["instants"] << " | "
       << cell(m["phase_rmse_pct"], "%.2f") << " |";
    for (const char* ev : {"IC", "FF", "HO", "TO"}) {
      if (!m["events"].contains(ev)) {
        md << " – |";
        continue;
      }
      const auto& e = m["events"][ev];
      md << " " << cell(e["median_ms"], "%.1f") << " [" << cell(e["iqr_ms"], "%.1f") << "], "
         << e["outliers_over_1s"] << " |";
    }
    const auto& c = m["interval_coverage_95"];
    md << " " << cell(c["angle"], "%.3f") << " / " << cell(c["velocity"], "%.3f") << " / " << cell(c["events"], "%.3f")
       << " |\n";
  }
  return md.str();
}

void write_lodo_outputs(const std::vector<LodoFold>& folds, const std::string& dir) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  for (const LodoFold& f : folds) write_outputs(f.result, (fs::path(dir) / f.held_out).string());
  const nlohmann::json j = lodo_json(folds);
  std::ofstream(fs::path(dir) / "metrics.json") << j.dump(2) << "\n";
  std::ofstream md(fs::path(dir) / "report.md");
  md << lodo_markdown(j);
  if (!md) throw std::runtime_error("cannot write " + (fs::path(dir) / "report.md").string());
}

}  // namespace gaitcast::validation

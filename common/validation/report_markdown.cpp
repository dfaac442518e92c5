// report.md: the paper's Table III, Fig. 6 and Fig. 7 layouts with our numbers beside the
// paper's, built from metrics.json so the two can never disagree.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "validation/paper_reference.hpp"
#include "validation/peers/peer_report.hpp"
#include "validation/report.hpp"

namespace gaitcast::validation {

namespace {

using nlohmann::json;

const char* const kSignalSymbol[kSignals] = {"q", "q'", "q''", "q'''"};
const char* const kHorizonLetter[kHorizons] = {"A (10 %)", "B (50 %)", "C (100 %)"};

std::string num(const json& v, const char* fmt = "%.1f") {
  if (!v.is_number()) return "–";
  const double x = v.get<double>();
  if (!std::isfinite(x)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, x);
  return buf;
}

std::string cell(const json& c) { return num(c["mean_pct"]) + " (" + num(c["std_pct"]) + ")"; }
std::string paper_cell(const paper::Cell& c) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f (%.1f)", c.mean_pct, c.std_pct);
  return buf;
}

/// Table III layout: joint x signal rows, horizons as columns, ours beside the paper's.
void table3(std::ostringstream& o, const json& traj, bool with_paper) {
  o << "| joint | signal |";
  for (const char* h : kHorizonLetter) o << " ours " << h << " |";
  if (with_paper) {
    for (const char* h : kHorizonLetter) o << " paper w/o exo " << h << " |";
    for (const char* h : kHorizonLetter) o << " paper exo " << h << " |";
  }
  o << "\n|---|---|" << (with_paper ? "---|---|---|---|---|---|---|---|---|\n" : "---|---|---|\n");
  for (Joint jt : kAllJoints)
    for (Signal s : kAllSignals) {
      o << "| " << to_string(jt) << " | " << kSignalSymbol[static_cast<int>(s)] << " |";
      for (int h = 0; h < kHorizons; ++h) o << " " << cell(traj[to_string(jt)][to_string(s)][horizon_key(h)]) << " |";
      if (with_paper) {
        const int j = static_cast<int>(jt), si = static_cast<int>(s);
        for (int h = 0; h < kHorizons; ++h) o << " " << paper_cell(paper::kTable3NoExo[j][si][h]) << " |";
        for (int h = 0; h < kHorizons; ++h) o << " " << paper_cell(paper::kTable3Exo[j][si][h]) << " |";
      }
      o << "\n";
    }
  o << "\nmean (std) of predicted − measured, % of the signal's range in the trial; legs pooled. "
       "n per cell: ";
  o << traj["knee"]["angle"]["0.1"]["n"] << " / " << traj["knee"]["angle"]["0.5"]["n"] << " / "
    << traj["knee"]["angle"]["1.0"]["n"] << " (A / B / C, per joint).\n\n";
}

void events_table(std::ostringstream& o, const json& ev) {
  o << "| event | n | median | q25 | q75 | p05 | p95 | IQR | > 1 s |\n|---|---|---|---|---|---|---|---|---|\n";
  for (GaitEvent e : kAllEvents) {
    if (!ev.contains(to_string(e))) continue;
    const json& s = ev[to_string(e)];
    o << "| " << to_string(e) << " | " << s["n"] << " | " << num(s["median_ms"]) << " | " << num(s["q25_ms"]) << " | "
      << num(s["q75_ms"]) << " | " << num(s["p05_ms"]) << " | " << num(s["p95_ms"]) << " | " << num(s["iqr_ms"])
      << " | " << s["outliers_over_1s"] << " |\n";
  }
  o << "\n";
}

void ratios_table(std::ostringstream& o, const json& r) {
  o << "| joint | signal |";
  for (const char* h : kHorizonLetter) o << " " << h << " |";
  o << "\n|---|---|---|---|---|\n";
  for (Joint jt : kAllJoints)
    for (Signal s : kAllSignals) {
      o << "| " << to_string(jt) << " | " << kSignalSymbol[static_cast<int>(s)] << " |";
      for (int h = 0; h < kHorizons; ++h)
        o << " " << num(r["trajectory_std"][to_string(jt)][to_string(s)][horizon_key(h)], "%.2f") << " |";
      o << "\n";
    }
  o << "\n| event IQR | ratio |\n|---|---|\n";
  for (auto it = r["events_iqr"].begin(); it != r["events_iqr"].end(); ++it)
    o << "| " << it.key() << " | " << num(it.value(), "%.2f") << " |\n";
  o << "\n";
}

void extras(std::ostringstream& o, const json& m, const json& b) {
  const json& c = m["interval_coverage_95"];
  const json& bc = b["interval_coverage_95"];
  o << "| | latent | mean-only |\n|---|---|---|\n";
  o << "| phase RMSE, % of a cycle | " << num(m["phase_rmse_pct"], "%.2f") << " | " << num(b["phase_rmse_pct"], "%.2f") << " |\n";
  o << "| 95 % coverage, angle | " << num(c["angle"], "%.3f") << " | " << num(bc["angle"], "%.3f") << " |\n";
  o << "| 95 % coverage, velocity | " << num(c["velocity"], "%.3f") << " | " << num(bc["velocity"], "%.3f") << " |\n";
  o << "| 95 % coverage, event time | " << num(c["events"], "%.3f") << " | " << num(bc["events"], "%.3f") << " |\n";
  const json& st = m["step_time_us"];
  const json& bst = b["step_time_us"];
  o << "| step time p50 / p99 / max, µs | " << num(st["p50"], "%.0f") << " / " << num(st["p99"], "%.0f") << " / "
    << num(st["max"], "%.0f") << " | " << num(bst["p50"], "%.0f") << " / " << num(bst["p99"], "%.0f") << " / "
    << num(bst["max"], "%.0f") << " |\n";
  const json& tt = m["step_time_us_tracking"];
  const json& btt = b["step_time_us_tracking"];
  o << "| tracking steps only, p50 / p99 / max, µs | " << num(tt["p50"], "%.0f") << " / " << num(tt["p99"], "%.0f")
    << " / " << num(tt["max"], "%.0f") << " | " << num(btt["p50"], "%.0f") << " / " << num(btt["p99"], "%.0f") << " / "
    << num(btt["max"], "%.0f") << " |\n\n";
}

}  // namespace

std::string report_markdown(const ValidationResult& res, const json& m) {
  std::ostringstream o;
  const bool loso = res.protocol == Protocol::Loso;
  const json& cfg = m["config"];
  o << "# gaitcast validation report (" << m["protocol"].get<std::string>() << ")\n\n";
  o << "Reproduces the evaluation of Tanghe et al. (§V, Tables I–III, Figs. 4–7). " << m["subjects"] << " subjects, "
    << m["trials"] << " trials, " << m["strides"] << " strides (IC→IC, both legs), " << m["instants"]
    << " evaluated instants. Model m = " << m["modes"] << (loso ? ", trained per fold on the other subjects" : "")
    << (res.model_path.empty() ? "" : (", model `" + res.model_path + "`")) << ". Estimator input: "
    << cfg["input"]["mode"].get<std::string>() << " velocities"
    << (res.config.run.input == InputMode::Causal
            ? " (causal differentiator, " + num(cfg["input"]["diff_cutoff_hz"], "%.0f") + " Hz, stamped at t − " +
                  num(json(1000.0 * m["input_delay_s_max"].get<double>()), "%.1f") + " ms)"
            : std::string(" (zero-lag filtfilt kinematics: non-causal)"))
    << "; MHE " << cfg["estimator"]["formulation"].get<std::string>() << ", N = " << cfg["estimator"]["window"]
    << ". Default event rule: " << m["default_event_rule"].get<std::string>() << ". Wall time "
    << num(m["wall_time_s"]) << " s with " << cfg["jobs"] << " job(s).\n\n";
  o << "**Warm-up.** The first stride of each trial — from the trial start until start + the duration of its first "
       "complete IC→IC stride (the stride of either leg that starts first) — is reported separately (see *Warm-up "
       "stride* below) and left out of the main tables and figures. Instants where the estimator is not locked, and "
       "predictions whose horizon passes the trial end, are excluded and counted (see *Excluded*).\n\n";
  if (res.config.calibration_walk_s > 0.0) {
    o << "**Calibration walk.** The first " << num(cfg["calibration_walk_s"]) << " s of each trial are not scored"
      << (res.protocol == Protocol::Personalize
              ? ": they adapted the model to the trial's subject (docs/method.md G40, prior " +
                    num(cfg["adaptation"]["prior_strides"]) + " strides); the baseline is the adapted mean"
              : "")
      << ". Events count only when their query, 0.2 s before, lies after it.\n\n";
  }

  o << "## Trajectory prediction (Table III)\n\n";
  table3(o, m["trajectory"], true);
  o << "The paper's *without exoskeleton* column is its LOSO experiment, *exo* its fixed-model experiment on a "
       "different population (Table I).\n\n";
  o << "### Mean-only baseline (m = 0, process noise × " << num(cfg["baseline_q_factor"], "%.2g") << ")\n\n";
  table3(o, m["baseline"]["trajectory"], false);

  o << "## Event prediction 0.2 s ahead (Fig. 6)\n\nError = predicted − true event time, ms (positive = predicted "
       "late), from the last estimate at or before 0.2 s before each true event. Quantiles are type 7 (numpy); "
       "outliers beyond 1 s are counted and kept in the quantiles.\n\n";
  for (auto it = m["events_by_rule"].begin(); it != m["events_by_rule"].end(); ++it) {
    o << "### Rule `" << it.key() << "`" << (it.key() == m["default_event_rule"] ? " (default)" : "") << "\n\n";
    events_table(o, it.value());
  }
  o << "### Mean-only baseline, rule `" << m["default_event_rule"].get<std::string>() << "`\n\n";
  events_table(o, m["baseline"]["events"]);
  o << "Paper (Fig. 6, text): without exoskeleton |median| < " << paper::kFig6NoExoMaxAbsMedianMs
    << " ms for all events, quartiles close to zero, HO the hardest; with exoskeleton medians IC "
    << paper::kFig6ExoMedianIcMs << " ms, TO " << paper::kFig6ExoMedianToMs << " ms, HO " << paper::kFig6ExoHoMs
    << " ms with " << paper::kFig6ExoHoOutliers << " of " << paper::kFig6ExoHoCount
    << " HO predictions beyond 1 s (rule eq. 36 = `next-cycle`). Box values are not printed in the paper.\n\n";

  o << "## Latent variables vs mean only (Fig. 7)\n\nRatio latent / mean-only of the trajectory error standard "
       "deviations and of the event-error interquartile ranges (< 1: the latent variables help).\n\n";
  ratios_table(o, m["ratios_latent_over_baseline"]);
  o << "Paper: without exoskeleton 5–30 % lower spread (ratios " << paper::kFig7NoExoRatioLo << "–"
    << paper::kFig7NoExoRatioHi << "); with exoskeleton trajectories up to 20 % lower (jerk not improved), FF IQR "
       "−30 %, other events +30 to +50 %.\n\n";

  o << "## Beyond the paper\n\n";
  extras(o, m, m["baseline"]);
  o << "Phase error against the phase interpolated linearly between consecutive true ICs of each leg. Coverage: "
       "fraction of measured values inside the predicted ±1.96 σ (angle and velocity pooled over joints, legs and "
       "horizons); 0.95 means calibrated. Step time: wall time of GaitEstimator::step() (all steps, start-up "
       "included), on this machine with " << cfg["jobs"] << " job(s); the paper reports 6 ms mean per instant for "
       "estimation + prediction.\n\n";

  o << peers_markdown(m);
  o << "## Warm-up stride (excluded from the above)\n\n";
  const json& w = m["warmup"];
  o << w["instants"] << " locked instants. Knee velocity error std A/B/C: "
    << num(w["trajectory"]["knee"]["velocity"]["0.1"]["std_pct"]) << " / "
    << num(w["trajectory"]["knee"]["velocity"]["0.5"]["std_pct"]) << " / "
    << num(w["trajectory"]["knee"]["velocity"]["1.0"]["std_pct"]) << " %; phase RMSE "
    << num(w["phase_rmse_pct"], "%.2f") << " %.\n\n";
  events_table(o, w["events"]);

  o << "## Excluded (counted, never dropped silently)\n\n| reason | count |\n|---|---|\n";
  for (auto it = m["excluded"].begin(); it != m["excluded"].end(); ++it) o << "| " << it.key() << " | " << it.value() << " |\n";
  o << "\n## Figures\n\n![Fig. 4-like](fig4_knee_velocity.png)\n\n![Fig. 5-like](fig5_time_to_ic.png)\n\n"
       "![Fig. 6-like](fig6_event_errors.png)\n\n![Fig. 7-like](fig7_ratios.png)\n";
  return o.str();
}

void write_outputs(const ValidationResult& res, const std::string& dir) {
  std::filesystem::create_directories(dir);
  const json m = metrics_json(res);
  {
    std::ofstream f(dir + "/metrics.json");
    f << m.dump(2) << '\n';
    if (!f) throw std::runtime_error("cannot write " + dir + "/metrics.json");
  }
  {
    std::ofstream f(dir + "/report.md");
    f << report_markdown(res, m);
    if (!f) throw std::runtime_error("cannot write " + dir + "/report.md");
  }
  write_csvs(res, dir);
}

}  // namespace gaitcast::validation

// The peers next to gaitcast: the same summaries as metrics.json's `events` and
// `phase_rmse_pct`, plus IQR ratios on every scored event and on the events both scored.
#include "validation/peers/peer_report.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace gaitcast::validation {

namespace {

using nlohmann::json;

/// Identity of a true event, to pair gaitcast's and a peer's errors for the same event.
using EventKey = std::tuple<std::int32_t, int, int, double>;
EventKey key(const EventError& e) { return {e.trial, static_cast<int>(e.leg), static_cast<int>(e.event), e.t_event_s}; }

std::vector<double> errors_of(const std::vector<EventError>& v, GaitEvent ev, const std::set<EventKey>* only) {
  std::vector<double> out;
  for (const EventError& e : v)
    if (e.event == ev && (!only || only->count(key(e)))) out.push_back(e.error_ms());
  return out;
}

json summary_json(const EventSummary& s) {
  return {{"n", s.n},           {"median_ms", s.median_ms}, {"q25_ms", s.q25_ms},
          {"q75_ms", s.q75_ms}, {"iqr_ms", s.iqr_ms()},     {"outliers_over_1s", s.outliers_over_1s}};
}

json count(const std::map<std::string, std::int64_t>& m, const std::string& k) {
  const auto it = m.find(k);
  return it == m.end() ? 0 : it->second;
}

json peer_json(const ModelRun& peer, const ModelRun& gc, int rule) {
  const std::vector<EventError>& pe = peer.main.events[0];  // a peer's rules are identical
  const std::vector<EventError>& ge = gc.main.events[static_cast<std::size_t>(rule)];
  std::set<EventKey> in_peer, both;
  for (const EventError& e : pe) in_peer.insert(key(e));
  for (const EventError& e : ge)
    if (in_peer.count(key(e))) both.insert(key(e));
  json j;
  j["instants"] = peer.main.instants;
  j["instants_without_prediction"] = count(peer.excluded, "instants_without_prediction");
  j["warmup_instants_without_prediction"] = count(peer.excluded, "warmup_instants_without_prediction");
  j["trials_never_predicting"] = peer.trials_never_locked;
  j["phase_rmse_pct"] = peer.main.phase_rmse_pct();
  j["events"] = json::object();
  j["paired_with_gaitcast"] = json::object();
  j["ratios_gaitcast_over_peer"]["events_iqr"] = json::object();
  for (GaitEvent ev : kAllEvents) {
    const EventSummary s = summarize_event_errors(errors_of(pe, ev, nullptr));
    if (s.n == 0) continue;
    j["events"][to_string(ev)] = summary_json(s);
    const EventSummary g = summarize_event_errors(errors_of(ge, ev, nullptr));
    if (g.n > 0) j["ratios_gaitcast_over_peer"]["events_iqr"][to_string(ev)] = g.iqr_ms() / s.iqr_ms();
    const EventSummary gp = summarize_event_errors(errors_of(ge, ev, &both));
    const EventSummary pp = summarize_event_errors(errors_of(pe, ev, &both));
    if (gp.n > 0)
      j["paired_with_gaitcast"][to_string(ev)] = {{"n", gp.n},
                                                  {"gaitcast_median_ms", gp.median_ms},
                                                  {"peer_median_ms", pp.median_ms},
                                                  {"gaitcast_iqr_ms", gp.iqr_ms()},
                                                  {"peer_iqr_ms", pp.iqr_ms()},
                                                  {"iqr_ratio_gaitcast_over_peer", gp.iqr_ms() / pp.iqr_ms()}};
  }
  j["ratios_gaitcast_over_peer"]["phase_rmse"] = gc.main.phase_rmse_pct() / peer.main.phase_rmse_pct();
  json ex = json::object();
  for (const auto& [k, n] : peer.excluded) ex[k] = n;
  j["excluded"] = ex;
  json se = json::object();
  for (const auto& [k, n] : peer.sensed_events) se[k] = n;
  j["sensed_events"] = se;
  j["warmup"] = {{"instants", peer.warmup.instants}, {"phase_rmse_pct", peer.warmup.phase_rmse_pct()}};
  return j;
}

std::string num(const json& v, const char* fmt = "%.1f") {
  if (!v.is_number()) return "–";
  const double x = v.get<double>();
  if (!std::isfinite(x)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, x);
  return buf;
}

/// "median / IQR (n)" of one event block.
std::string event_cell(const json& events, const char* ev) {
  if (!events.contains(ev)) return "–";
  const json& s = events[ev];
  return num(s["median_ms"]) + " / " + num(s["iqr_ms"]) + " (" + std::to_string(s["n"].get<std::int64_t>()) + ")";
}

}  // namespace

json peers_json(const ValidationResult& res, int rule) {
  json j = json::object();
  const PeerResults& pr = res.peers;
  if (!pr.not_run.empty()) j["not_run"] = pr.not_run;
  if (!res.config.peers.enabled) j["not_run"] = "disabled (--no-peers)";
  json sensed = json::array();
  for (GaitEvent ev : res.config.run.event_sensor.events) sensed.push_back(to_string(ev));
  j["sensor_kinds"] = sensed;
  j["kinematic_ic_rule"] = "hip flexion peak in late swing (5 deg hysteresis, causal) + offset learned per fold (G21)";
  j["trials_without_fit"] = pr.trials_without_fit;
  const PeerTrainingConfig& tc = res.config.peers.training;
  j["training"] = {{"nu_grid", tc.nu_grid}, {"eta_grid", tc.eta_grid}, {"oscillators", tc.oscillators},
                   {"detector_hysteresis_rad", tc.detector_hysteresis_rad},
                   {"detector_min_interval_strides", tc.detector_min_interval_strides}};
  for (const std::string& name : peer_names()) {
    const auto it = pr.runs.find(name);
    if (it != pr.runs.end()) j[name] = peer_json(it->second, res.latent, rule);
  }
  json fits = json::array();
  for (const PeerFoldInfo& f : pr.folds) {
    json fj = {{"fold", f.fold}};
    if (f.fold >= 0 && static_cast<std::size_t>(f.fold) < res.folds.size()) fj["held_out"] = res.folds[f.fold].held_out;
    if (f.settings) {
      const PeerSettings& s = *f.settings;
      fj["timer_ic_offset_s"] = s.timer.ic_offset_s;
      fj["timer_offset_pairs"] = s.timer_offset_pairs;
      fj["oscillator_nu"] = s.oscillator.nu;
      fj["oscillator_eta"] = s.oscillator.eta;
      fj["oscillator_ic_phase_offset"] = s.oscillator.ic_phase_offset;
      fj["oscillator_train_phase_rmse_pct"] = s.oscillator_train_phase_rmse_pct;
    } else {
      fj["failure"] = f.failure;
    }
    fits.push_back(fj);
  }
  j["fits"] = fits;
  return j;
}

std::string peers_markdown(const json& m) {
  if (!m.contains("peers")) return "";
  const json& p = m["peers"];
  std::ostringstream o;
  o << "## Peer baselines (what exoskeleton controllers use instead; docs/method.md G21–G23)\n\n";
  if (p.contains("not_run")) {
    o << "Not run: " << p["not_run"].get<std::string>() << ".\n\n";
    return o.str();
  }
  o << "Same instants, same scoring: events 0.2 s ahead from the last prediction at or before t_event − 0.2 s, "
       "phase against the IC-interpolated phase, warm-up stride apart. Sensed events: "
    << (p["sensor_kinds"].empty() ? std::string("none (timer ICs from the hip flexion peak + learned offset)")
                                  : p["sensor_kinds"].dump() + ", the same reports gaitcast gets")
    << ". Cells: median / IQR (n), ms.\n\n";
  o << "| method | IC | FF | HO | TO | phase RMSE, % | instants scored | instants without prediction |\n"
       "|---|---|---|---|---|---|---|---|\n";
  auto row = [&](const std::string& name, const json& ev, const json& phase, const json& inst, const json& without) {
    o << "| " << name;
    for (const char* e : {"IC", "FF", "HO", "TO"}) o << " | " << event_cell(ev, e);
    o << " | " << num(phase, "%.2f") << " | " << inst << " | " << (without.is_number() ? without.dump() : "–") << " |\n";
  };
  row("gaitcast", m["events"], m["phase_rmse_pct"], m["instants"], json());
  row("mean-only", m["baseline"]["events"], m["baseline"]["phase_rmse_pct"], m["baseline"]["instants"], json());
  for (const std::string& name : peer_names())
    if (p.contains(name))
      row(name, p[name]["events"], p[name]["phase_rmse_pct"], p[name]["instants"], p[name]["instants_without_prediction"]);
  o << "\nRatios gaitcast / peer (< 1: gaitcast better): event IQR over every event each scored, and over the events "
       "both scored (paired, n); phase RMSE.\n\n| peer | IC | FF | HO | TO | phase RMSE |\n|---|---|---|---|---|---|\n";
  for (const std::string& name : peer_names()) {
    if (!p.contains(name)) continue;
    const json& r = p[name]["ratios_gaitcast_over_peer"];
    const json& pw = p[name]["paired_with_gaitcast"];
    o << "| " << name;
    for (const char* e : {"IC", "FF", "HO", "TO"}) {
      o << " | " << num(r["events_iqr"].contains(e) ? r["events_iqr"][e] : json(), "%.2f");
      if (pw.contains(e))
        o << " (paired " << num(pw[e]["iqr_ratio_gaitcast_over_peer"], "%.2f") << ", n " << pw[e]["n"] << ")";
    }
    o << " | " << num(r["phase_rmse"], "%.2f") << " |\n";
  }
  o << "\n";
  return o.str();
}

void write_peers_csv(const ValidationResult& res, const std::string& dir) {
  const std::string path = dir + "/peers.csv";
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path);
  const int rule = static_cast<int>(res.config.run.predictor.rule);
  f << "method,event,n,median_ms,q25_ms,q75_ms,iqr_ms,outliers_over_1s,phase_rmse_pct,gaitcast_over_method_iqr\n";
  auto cell = [&](double x) {
    if (std::isfinite(x)) f << x;
  };
  auto rows = [&](const std::string& name, const MetricBlock& b, int r) {
    for (GaitEvent ev : kAllEvents) {
      const EventSummary s = summarize_event_errors(b.event_errors_ms(r, ev));
      if (s.n == 0) continue;
      const EventSummary g = summarize_event_errors(res.latent.main.event_errors_ms(rule, ev));
      f << name << ',' << to_string(ev) << ',' << s.n << ',';
      cell(s.median_ms), f << ',', cell(s.q25_ms), f << ',', cell(s.q75_ms), f << ',', cell(s.iqr_ms());
      f << ',' << s.outliers_over_1s << ',';
      cell(b.phase_rmse_pct());
      f << ',';
      cell(g.iqr_ms() / s.iqr_ms());
      f << '\n';
    }
  };
  rows("gaitcast", res.latent.main, rule);
  rows("mean_only", res.baseline.main, rule);
  for (const std::string& name : peer_names()) {
    const auto it = res.peers.runs.find(name);
    if (it != res.peers.runs.end()) rows(name, it->second.main, 0);
  }
  if (!f) throw std::runtime_error("write failed: " + path);
}

}  // namespace gaitcast::validation

// gaitcast model-info: what a model file holds (modes, variance, event timings, provenance).
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.hpp"
#include "model/model_io.hpp"

namespace gaitcast::cli {

namespace {
nlohmann::json info_json(const GaitModel& m, const std::string& path) {
  const auto& st = m.stats();
  const auto& pv = m.provenance();
  nlohmann::json j;
  j["file"] = path;
  j["schema_version"] = kModelSchemaVersion;
  j["modes"] = m.modes();
  j["harmonics"] = m.harmonics();
  j["points"] = m.hyperparameters().points;
  j["sigma2"] = m.sigma2();
  j["explained_variance"] = std::vector<double>(st.explained_variance.data(), st.explained_variance.data() + st.explained_variance.size());
  j["explained_variance_total"] = st.explained_variance.sum();
  for (GaitEvent ev : kModelledEvents) {
    if (m.has_event(ev)) j["mean_event_timing"][to_string(ev)] = m.mean_event_phase(ev);
  }
  j["stride_time_s"] = {{"min", st.stride_time_min_s}, {"mean", st.stride_time_mean_s}, {"max", st.stride_time_max_s}};
  j["phase_offset"] = {{"min", st.phase_offset_min}, {"mean", st.phase_offset_mean}, {"max", st.phase_offset_max}};
  j["fourier_fit_rel_rms"] = st.fourier_fit_rel_rms;
  int files_with_strides = 0;
  for (const auto& f : pv.files) files_with_strides += f.strides > 0 ? 1 : 0;
  j["provenance"] = {{"files", pv.files.size()},
                     {"trial_files_used", files_with_strides},
                     {"subjects", pv.subjects},
                     {"strides_used", pv.strides_used},
                     {"strides_rejected", pv.strides_rejected},
                     {"files_rejected", pv.files_rejected.size()},
                     {"solver", pv.solver},
                     {"created_utc", pv.created_utc},
                     {"tool_version", pv.tool_version}};
  if (pv.adapted_from) {
    const ModelAdaptation& a = *pv.adapted_from;
    j["provenance"]["adapted_from"] = {{"model", a.base_model},          {"sha256", a.base_model_sha256},
                                       {"prior_strides", a.prior_strides}, {"strides", a.strides},
                                       {"recenter_latent", a.recenter_latent}, {"base_sigma2", a.base_sigma2},
                                       {"base_subjects", a.base_subjects}, {"base_strides_used", a.base_strides_used}};
  }
  const auto& c = m.calibration();
  if (c.calibrated()) {
    nlohmann::json ev = nlohmann::json::object();
    for (GaitEvent e : kAllEvents) ev[to_string(e)] = c.event[static_cast<std::size_t>(e)];
    j["calibration"] = {{"angle_std_scale", c.angle}, {"velocity_std_scale", c.velocity}, {"event_std_scale", ev},
                        {"folds", c.folds}, {"target", c.target}, {"samples", c.samples},
                        {"event_folds", c.event_folds}, {"event_sensor", c.event_sensor}};
  } else {
    j["calibration"] = nullptr;
  }
  const SubjectTiming& t = m.subject_timing();
  j["subject_timing"] = nullptr;
  if (t.known()) {  // G42
    for (Leg leg : {Leg::Left, Leg::Right}) {
      nlohmann::json off = nlohmann::json::object(), n = nlohmann::json::object();
      for (GaitEvent e : kAllEvents) {
        off[to_string(e)] = t.offset[static_cast<std::size_t>(leg)][static_cast<std::size_t>(e)];
        n[to_string(e)] = t.events[static_cast<std::size_t>(leg)][static_cast<std::size_t>(e)];
      }
      j["subject_timing"][leg == Leg::Left ? "L" : "R"] = {{"offset_cycles", off}, {"events", n}};
    }
  }
  return j;
}
}  // namespace

Command add_model_info(CLI::App& app) {
  auto* sub = app.add_subcommand("model-info", "Summarize a model file");
  auto path = std::make_shared<std::string>();
  auto as_json = std::make_shared<bool>(false);
  sub->add_option("model", *path, "Model file (JSON)")->required();
  sub->add_flag("--json", *as_json, "Machine-readable output");
  return [path, as_json]() {
    const GaitModel m = load_model(*path);
    const nlohmann::json j = info_json(m, *path);
    if (*as_json) {
      std::printf("%s\n", j.dump(2).c_str());
      return 0;
    }
    const auto& st = m.stats();
    std::printf("model %s (schema v%d)\n", path->c_str(), kModelSchemaVersion);
    std::printf("  modes m = %d, harmonics K = %d, points d = %d, sigma2 = %.4g\n", m.modes(), m.harmonics(),
                m.hyperparameters().points, m.sigma2());
    std::printf("  explained variance per mode:");
    for (Eigen::Index i = 0; i < st.explained_variance.size(); ++i) std::printf(" %.1f%%", 100 * st.explained_variance(i));
    std::printf("  (total %.1f%%)\n", 100 * st.explained_variance.sum());
    std::printf("  mean event timing:");
    for (GaitEvent ev : kModelledEvents) {
      if (m.has_event(ev)) {
        std::printf(" %s %.3f", to_string(ev), m.mean_event_phase(ev));
      } else {
        std::printf(" %s (not in training data)", to_string(ev));
      }
    }
    std::printf("\n  stride time %.2f .. %.2f s (mean %.2f), s_l - s_r %.3f .. %.3f\n", st.stride_time_min_s,
                st.stride_time_max_s, st.stride_time_mean_s, st.phase_offset_min, st.phase_offset_max);
    std::printf("  Fourier fit residual %.2f %% RMS\n", 100 * st.fourier_fit_rel_rms);
    const auto& pv = m.provenance();
    std::printf("  provenance: %d subjects, %d strides (%s), created %s by %s\n", pv.subjects, pv.strides_used,
                pv.solver.c_str(), pv.created_utc.c_str(), pv.tool_version.c_str());
    for (const auto& [reason, n] : pv.strides_rejected) std::printf("    strides rejected %d: %s\n", n, reason.c_str());
    std::printf("    %zu files hashed (sha256); %zu files rejected\n", pv.files.size(), pv.files_rejected.size());
    if (pv.adapted_from) {
      const ModelAdaptation& a = *pv.adapted_from;
      std::printf("  adapted (docs/method.md G40) from %s (sha256 %s; %d subjects, %d strides, sigma2 %.4g)\n",
                  a.base_model.c_str(), a.base_model_sha256.c_str(), a.base_subjects, a.base_strides_used,
                  a.base_sigma2);
      std::printf("    with %d strides of this person, prior strength n0 = %g strides%s\n", a.strides,
                  a.prior_strides, a.recenter_latent ? ", latent mean re-centred" : "");
    }
    const auto& c = m.calibration();
    if (c.calibrated()) {
      std::printf("  uncertainty calibration (%d folds, target %.2f): std x angle %.2f, velocity %.2f, IC %.2f, FF %.2f, HO %.2f, TO %.2f\n",
                  c.folds, c.target, c.angle, c.velocity, c.event[0], c.event[1], c.event[2], c.event[3]);
      std::printf("  event factors from folds holding out each %s (G14), foot sensor in the folds: %s\n",
                  c.event_folds.empty() ? "subject" : c.event_folds.c_str(),
                  c.event_sensor.empty() ? "none" : c.event_sensor.c_str());
    } else {
      std::printf("  uncertainty calibration: none (train with --calibration-folds > 0)\n");
    }
    const SubjectTiming& t = m.subject_timing();
    if (t.known()) {
      for (Leg leg : {Leg::Left, Leg::Right}) {
        const auto l = static_cast<std::size_t>(leg);
        std::printf("  this person's event timing %s (G42), cycles after the model's (events): IC %+.3f (%d), FF %+.3f (%d), HO %+.3f (%d), TO %+.3f (%d)\n",
                    leg == Leg::Left ? "L" : "R", t.offset[l][0], t.events[l][0], t.offset[l][1], t.events[l][1],
                    t.offset[l][2], t.events[l][2], t.offset[l][3], t.events[l][3]);
      }
    }
    return 0;
  };
}

}  // namespace gaitcast::cli

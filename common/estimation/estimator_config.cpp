#include "estimation/estimator_config.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace gaitcast {

const char* to_string(MheFormulation f) { return f == MheFormulation::Full ? "full" : "condensed"; }

MheFormulation parse_formulation(const std::string& text) {
  if (text == "condensed") return MheFormulation::Condensed;
  if (text == "full") return MheFormulation::Full;
  throw std::invalid_argument("formulation = '" + text + "' is invalid (allowed: condensed, full)");
}

namespace {
template <typename T>
void check(bool ok, const char* key, T value, const char* range) {
  if (ok) return;
  std::ostringstream o;
  o << "estimator config: " << key << " = " << value << " is invalid (allowed: " << range << ")";
  throw std::invalid_argument(o.str());
}
bool pos(double x) { return std::isfinite(x) && x > 0; }
}  // namespace

void validate(const EstimatorConfig& c) {
  check(c.window >= 1 && c.window <= 200, "window", c.window, "1..200");
  check(pos(c.sample_time_s) && c.sample_time_s <= 0.1, "sample_time_s", c.sample_time_s, "(0, 0.1] s");
  check(std::isfinite(c.velocity_noise_std) && c.velocity_noise_std >= 0 && c.velocity_noise_std < 10,
        "velocity_noise_std", c.velocity_noise_std, "[0, 10) rad/s");
  check(pos(c.q_v), "q_v", c.q_v, "> 0");
  check(pos(c.q_s), "q_s", c.q_s, "> 0");
  check(pos(c.q_x), "q_x", c.q_x, "> 0");
  check(pos(c.latent_bound), "latent_bound", c.latent_bound, "> 0");
  check(pos(c.v_min) && c.v_min < 10, "v_min", c.v_min, "(0, 10) 1/s");
  check(std::isfinite(c.v_max) && c.v_max > c.v_min && c.v_max < 10, "v_max", c.v_max, "(v_min, 10) 1/s");
  check(std::isfinite(c.ds_min) && c.ds_min > 0 && c.ds_min < 1, "ds_min", c.ds_min, "(0, 1)");
  check(std::isfinite(c.ds_max) && c.ds_max > c.ds_min && c.ds_max < 1, "ds_max", c.ds_max, "(ds_min, 1)");
  check(c.max_evaluations >= 1 && c.max_evaluations <= 100000, "max_evaluations", c.max_evaluations, "1..100000");
  check(c.max_evaluations_full >= 1 && c.max_evaluations_full <= 100000, "max_evaluations_full",
        c.max_evaluations_full, "1..100000");
  check(std::isfinite(c.ftol_rel) && c.ftol_rel >= 0, "ftol_rel", c.ftol_rel, ">= 0");
  check(std::isfinite(c.xtol_rel) && c.xtol_rel >= 0, "xtol_rel", c.xtol_rel, ">= 0");
  check(std::isfinite(c.ftol_rel_full) && c.ftol_rel_full >= 0, "ftol_rel_full", c.ftol_rel_full, ">= 0");
  check(pos(c.init_window_s) && c.init_window_s <= 5, "init_window_s", c.init_window_s, "(0, 5] s");
  check(c.init_phase_grid >= 4 && c.init_phase_grid <= 360, "init_phase_grid", c.init_phase_grid, "4..360");
  check(c.init_speed_grid >= 1 && c.init_speed_grid <= 50, "init_speed_grid", c.init_speed_grid, "1..50");
  check(c.init_candidates >= 1 && c.init_candidates <= c.init_phase_grid * c.init_speed_grid, "init_candidates",
        c.init_candidates, "1..phase_grid*speed_grid");
  check(pos(c.init_sigma_ds), "init_sigma_ds", c.init_sigma_ds, "> 0");
  check(std::isfinite(c.walking_rms_fraction) && c.walking_rms_fraction >= 0 && c.walking_rms_fraction < 1,
        "walking_rms_fraction", c.walking_rms_fraction, "[0, 1)");
  check(c.nis_window >= 1 && c.nis_window <= 10000, "nis_window", c.nis_window, "1..10000");
  check(pos(c.divergence_nis_per_dof), "divergence_nis_per_dof", c.divergence_nis_per_dof, "> 0");
  check(c.divergence_steps >= 1, "divergence_steps", c.divergence_steps, ">= 1");
  check(std::isfinite(c.divergence_ratio) && c.divergence_ratio >= 1, "divergence_ratio", c.divergence_ratio, ">= 1");
  check(pos(c.adapt_nis_per_dof), "adapt_nis_per_dof", c.adapt_nis_per_dof, "> 0");
  check(std::isfinite(c.adapt_ratio) && c.adapt_ratio >= 1, "adapt_ratio", c.adapt_ratio, ">= 1");
  check(pos(c.adapt_baseline_s), "adapt_baseline_s", c.adapt_baseline_s, "> 0 s");
  check(pos(c.adapt_max_s), "adapt_max_s", c.adapt_max_s, "> 0 s");
  check(std::isfinite(c.max_variance_scale) && c.max_variance_scale >= 1, "max_variance_scale", c.max_variance_scale, ">= 1");
  check(std::isfinite(c.adapt_q_factor) && c.adapt_q_factor >= 1 && c.adapt_q_factor <= 1e6, "adapt_q_factor",
        c.adapt_q_factor, "[1, 1e6]");
  check(pos(c.gap_reset_s), "gap_reset_s", c.gap_reset_s, "> 0 s");
  check(pos(c.event_sigma), "event_sigma", c.event_sigma, "> 0");
  validate(c.sensed);
}

const char* to_string(SolverStatus s) {
  switch (s) {
    case SolverStatus::NotRun: return "not_run";
    case SolverStatus::Success: return "success";
    case SolverStatus::FtolReached: return "ftol_reached";
    case SolverStatus::XtolReached: return "xtol_reached";
    case SolverStatus::MaxEvalReached: return "maxeval_reached";
    case SolverStatus::MaxTimeReached: return "maxtime_reached";
    case SolverStatus::StopvalReached: return "stopval_reached";
    case SolverStatus::RoundoffLimited: return "roundoff_limited";
    case SolverStatus::ForcedStop: return "forced_stop";
    case SolverStatus::Failure: return "failure";
    case SolverStatus::InvalidArgs: return "invalid_args";
    case SolverStatus::OutOfMemory: return "out_of_memory";
  }
  return "unknown";
}

bool solver_ok(SolverStatus s) {
  switch (s) {
    case SolverStatus::Success:
    case SolverStatus::FtolReached:
    case SolverStatus::XtolReached:
    case SolverStatus::MaxEvalReached:
    case SolverStatus::MaxTimeReached:
    case SolverStatus::StopvalReached:
    case SolverStatus::RoundoffLimited:
      return true;
    default:
      return false;
  }
}

const char* to_string(EstimatorMode m) {
  switch (m) {
    case EstimatorMode::WaitingForData: return "waiting_for_data";
    case EstimatorMode::Initializing: return "initializing";
    case EstimatorMode::NotWalking: return "not_walking";
    case EstimatorMode::Tracking: return "tracking";
  }
  return "unknown";
}

}  // namespace gaitcast

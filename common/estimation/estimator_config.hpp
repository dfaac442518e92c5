#pragma once
/// @file estimator_config.hpp
/// @brief Settings of the moving horizon estimator (paper §IV-B); defaults are Table II.

#include <cstdint>
#include <string>

#include "estimation/sensed_events.hpp"

namespace gaitcast {

/// How the MHE problem (eq. 18–24) is posed to the solver.
enum class MheFormulation : std::uint8_t {
  /// Decision variable: the state at the window's oldest sample (m+3 variables); the window's
  /// states follow the process model (eq. 19 with e_p = 0) and process noise enters through the
  /// arrival cost. Real-time default.
  Condensed = 0,
  /// As in the paper: every state x_0..x_N is a decision variable ((N+1)(m+3) variables) with
  /// the process-noise penalty of eq. (18). SLSQP is dense, so this costs O(n^3) per iteration.
  Full = 1,
};

const char* to_string(MheFormulation f);
/// "condensed" / "full"; throws std::invalid_argument naming the value otherwise.
MheFormulation parse_formulation(const std::string& text);

struct EstimatorConfig {
  MheFormulation formulation = MheFormulation::Condensed;
  int window = 10;           ///< N, samples in the window (Table II); 1..200
  double sample_time_s = 0.01;  ///< Delta t, the nominal sample time the process noise refers to (Table II)

  /// Sensor noise on the measured joint velocities, rad/s (std), added to eq. (30)'s R (G1).
  double velocity_noise_std = 0.05;

  // Process noise per nominal sample (eq. 26), scaled by elapsed time / sample_time_s; lower
  // than Table II's 1e-6 (why: docs/estimator.md "Defaults that differ from Table II").
  double q_v = 1e-7;  ///< Q_v, s^-2
  double q_s = 1e-8;  ///< Q_sl = Q_sr
  double q_x = 1e-7;  ///< Q_x (per latent variable)

  // Bounds (eq. 22–24, Table II).
  double latent_bound = 5.0;  ///< |x*_i| <= latent_bound
  /// s^-1 (Table II). A model trained on slower strides lowers it (docs/method.md G12).
  double v_min = 0.4;
  double v_max = 1.5;         ///< s^-1
  double ds_min = 0.45;       ///< lower bound on s_l - s_r
  double ds_max = 0.55;       ///< upper bound on s_l - s_r

  // Solver (NLopt LD_SLSQP, G3).
  /// Objective calls per step (NLopt maxeval), the real-time cap (Kühl et al. 2011, the paper's
  /// ref. [39]); hitting it is MaxEvalReached with the best point kept.
  int max_evaluations = 10;
  /// The same cap for the full formulation, whose (N+1)(m+3) variables need more iterations.
  int max_evaluations_full = 200;
  /// Stopping tolerances: the warm start is within a sample of the optimum, tighter values only
  /// add evaluations (docs/estimator.md "Defaults that differ from Table II").
  double ftol_rel = 1e-4;
  double xtol_rel = 1e-4;
  /// The full formulation's stopping tolerance (it does not use xtol; see estimator.cpp).
  double ftol_rel_full = 1e-10;

  // Start-up without prior knowledge of phase (G4).
  double init_window_s = 0.6;
  int init_phase_grid = 24;
  int init_speed_grid = 5;
  int init_candidates = 3;
  double init_sigma_ds = 0.02;  ///< prior std of s_l - s_r around the model's mean at start-up
  /// Walking is assumed only when the measured velocity RMS over the start-up buffer reaches
  /// this fraction of the model's mean-gait velocity RMS (otherwise: not walking, keep waiting).
  double walking_rms_fraction = 0.25;

  // Conformance and divergence (normalized innovation squared, NIS).
  int nis_window = 25;              ///< samples averaged for the windowed conformance statistic
  double divergence_nis_per_dof = 30.0;  ///< windowed NIS / dof above this counts as non-conforming
  int divergence_steps = 30;        ///< consecutive non-conforming steps that trigger re-initialization
  /// G5: non-conforming only above max(divergence_nis_per_dof, divergence_ratio *
  /// min(f, divergence_nis_per_dof)), f the subject's own level. 1 = the fixed threshold only.
  double divergence_ratio = 3.0;

  /// G6: while the windowed NIS per dof exceeds adapt_nis_per_dof and adapt_ratio times its
  /// slow baseline (adapt_baseline_s), the process noise of v and s is multiplied by adapt_q_factor.
  double adapt_nis_per_dof = 1.5;
  double adapt_ratio = 3.0;
  double adapt_baseline_s = 5.0;
  double adapt_q_factor = 100.0;
  /// G6: the boost lasts at most this long without a break; a level still high after it
  /// becomes the baseline (a lasting change, not a transient).
  double adapt_max_s = 0.5;
  /// Upper limit of GaitEstimate::variance_scale (the NIS baseline used to widen predictions).
  double max_variance_scale = 25.0;

  // Gaps between samples.
  double gap_reset_s = 0.75;  ///< a gap longer than this re-initializes the estimator

  /// Extra standard deviation of event measurements (paper §VI), cycles.
  double event_sigma = 0.01;
  /// Checks and timing adaptation of sensed events (docs/method.md G8, G9).
  SensedEventConfig sensed;
};

/// Checks every field; throws std::invalid_argument naming the key, the value and the range.
void validate(const EstimatorConfig& cfg);

/// Outcome of one solve, mapped on purpose from every NLopt 2.7 result and exception.
enum class SolverStatus : std::uint8_t {
  NotRun = 0,        ///< no solve this step (initializing, no data)
  Success = 1,       ///< NLOPT_SUCCESS
  FtolReached = 2,   ///< NLOPT_FTOL_REACHED
  XtolReached = 3,   ///< NLOPT_XTOL_REACHED
  MaxEvalReached = 4,   ///< NLOPT_MAXEVAL_REACHED: real-time cap hit; best point kept
  MaxTimeReached = 5,   ///< NLOPT_MAXTIME_REACHED
  StopvalReached = 6,   ///< NLOPT_STOPVAL_REACHED
  RoundoffLimited = 7,  ///< nlopt::roundoff_limited thrown: best point kept (usually fine)
  ForcedStop = 8,       ///< nlopt::forced_stop thrown
  Failure = 9,          ///< NLOPT_FAILURE (std::runtime_error): best point kept if finite
  InvalidArgs = 10,     ///< std::invalid_argument (e.g. start outside bounds): a bug, flagged
  OutOfMemory = 11,     ///< std::bad_alloc
};
const char* to_string(SolverStatus s);
/// True when the returned point is a converged or acceptable solution.
bool solver_ok(SolverStatus s);

/// What the estimator is doing.
enum class EstimatorMode : std::uint8_t {
  WaitingForData = 0,  ///< nothing received yet
  Initializing = 1,    ///< filling the start-up buffer; no usable estimate
  NotWalking = 2,      ///< velocities too small to be walking; waiting
  Tracking = 3,        ///< locked on; estimates usable
};
const char* to_string(EstimatorMode m);

}  // namespace gaitcast

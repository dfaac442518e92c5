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

  /// Sensor noise on the measured joint velocities, rad/s (std), added to the model's
  /// R = v^2 sigma^2 of eq. (30), which only describes how far strides deviate from the PPCA
  /// model. Without it a very regular training set (small sigma^2) makes noisy sensors look
  /// non-conforming. 0.05 rad/s ~ 3 deg/s, a causally differentiated 100 Hz signal.
  double velocity_noise_std = 0.05;

  // Process noise per nominal sample (eq. 26, Table II); scaled by elapsed time / sample_time_s.
  // Table II has q_v = q_s = q_x = 1e-6, "determined manually, by order of magnitude" on the
  // paper's treadmill data. Measured here instead:
  // - q_s: with 1e-6 the phase random walk absorbs a 2 % bias of v on synthetic walks with known
  //   truth (amplitude and speed are confounded in eq. 29); 1e-7 keeps v within 0.8 %.
  // - all three 10x lower again (q_v = q_x = 1e-7, q_s = 1e-8): leave-one-subject-out on
  //   cmu-walk, knee velocity error std 6.3/10.0/13.5 -> 5.9/8.5/12.2 % at A/B/C, event IQRs
  //   down 10-25 %, latent model better than the mean-only one (median std ratio 1.01 -> 0.92).
  //   Short overground trials give the estimator little time; sudden changes are followed by
  //   the adaptive boost below instead.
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

  // Solver (NLopt LD_SLSQP).
  /// Objective calls per step (NLopt maxeval), the real-time cap. The warm start is within a
  /// sample of the optimum, so a few SLSQP iterations suffice (cf. the real-time iteration
  /// scheme of Kühl et al. 2011, the paper's ref. [39], which does one per sample); tracking
  /// accuracy was the same for caps of 4 to 40 on synthetic walks. Hitting it is reported as
  /// MaxEvalReached with the best point kept.
  int max_evaluations = 10;
  /// The same cap for the full formulation, whose (N+1)(m+3) variables need more iterations.
  int max_evaluations_full = 200;
  /// Stopping tolerances. The warm start is within a sample of the optimum; tighter values
  /// only add evaluations: 1e-6/1e-5 took 8.7 evaluations per step, 1e-4/1e-4 takes 3.3, with the
  /// same leave-one-subject-out accuracy on cmu-walk (knee velocity error std 5.9/8.5/12.2 vs
  /// 5.9/8.5/12.1 %, phase RMSE 1.30 % both) and on synthetic walks.
  double ftol_rel = 1e-4;
  double xtol_rel = 1e-4;
  /// The full formulation's stopping tolerance (it does not use xtol; see estimator.cpp).
  double ftol_rel_full = 1e-10;

  // Start-up (no prior knowledge of phase): grid search over phase and speed on a buffer of
  // init_window_s seconds, refine the best candidates, then start the MHE on the buffer.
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
  /// A subject the model fits less well has a higher NIS level of its own, f: it is
  /// non-conforming only above max(divergence_nis_per_dof, divergence_ratio *
  /// min(f, divergence_nis_per_dof)), i.e. well above its own level, at most divergence_ratio
  /// times the fixed threshold. f is a slow average (adapt_baseline_s) of the windowed NIS per
  /// dof over conforming steps only; it starts at most at divergence_nis_per_dof /
  /// divergence_ratio (so the fixed threshold holds until the subject has shown its level) and
  /// survives re-initializations: a fault or a wrong lock never raises it, so neither can
  /// excuse itself. With the fixed threshold alone, a synthetic soak subject at ~32 per dof
  /// (phase within 3 %, v within 5 % of the truth throughout) re-initialized every ~5 s
  /// (tests/system/test_bridge_pipeline.cpp, docs/reliability.md). Subjects the model fits
  /// (f below divergence_nis_per_dof / divergence_ratio, ~2 on synthetic and ~3 on real walks)
  /// see the fixed threshold. 1 = the fixed threshold only.
  double divergence_ratio = 3.0;

  /// Adaptive process noise: while the windowed NIS per dof exceeds both adapt_nis_per_dof
  /// (under the model it is chi-square/dof with 6 x nis_window dof: 1 +- 0.12 at the defaults)
  /// and adapt_ratio times its own slow baseline (an average over adapt_baseline_s while not
  /// adapting), the process noise of v and s_l/s_r is multiplied by adapt_q_factor, so a sudden
  /// change of speed is followed within a stride instead of several (1 disables). The relative
  /// test matters on real data: there the NIS sits at ~3 per dof for a well-tracked subject
  /// (the model's sigma^2 is the population's, not this subject's), and an absolute threshold
  /// kept the boost on 79-100 % of the time, trading the latent model's accuracy away.
  double adapt_nis_per_dof = 1.5;
  double adapt_ratio = 3.0;
  double adapt_baseline_s = 5.0;
  double adapt_q_factor = 100.0;
  /// The boost lasts at most this long without a break; a NIS level still high after it is
  /// the new normal (e.g. a speed the model fits less well) and becomes the baseline. Without
  /// this limit the baseline, frozen while adapting, never caught up: after a sudden 1.5x
  /// speed-up on synthetic walks the boost stayed on for good and v wandered +-7 % around the
  /// truth, never within 3 % for half a stride (tests/unit/test_estimator_faults.cpp,
  /// docs/reliability.md). Measured re-lock after that speed-up (ramp end to |v error| < 3 %):
  /// 0.27 s at 0.5 s and 0.75 s, 0.93 s at 1 s, 1.17 s at 1.5 s; the LOSO regression on
  /// cmu-walk and the synthetic accuracy tests are unchanged at 0.5 s.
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

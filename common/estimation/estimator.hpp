#pragma once
/// @file estimator.hpp
/// @brief The online estimation phase (paper §IV-B): a moving horizon estimator of
/// x = [v, s_l, s_r, x*] from joint velocities, solved with NLopt SLSQP with bounds.
///
/// One GaitEstimator per subject. It shares the read-only GaitModel and owns a workspace
/// sized at construction, so a step allocates nothing in this code (NLopt's own per-call
/// allocations are measured in tests/bench). Not thread-safe: one thread per estimator.
///
/// Life cycle: WaitingForData -> Initializing (start-up buffer: grid search over phase and
/// speed, best candidates refined, arrival cost and first window from the buffer) -> Tracking. While
/// tracking, a divergence (windowed NIS above threshold for several steps), repeated solver
/// failures or a gap longer than gap_reset_s re-initialize it, flagged in the estimate.

#include <memory>
#include <vector>

#include "estimation/arrival_cost.hpp"
#include "estimation/conformance_monitor.hpp"
#include "estimation/estimator_config.hpp"
#include "estimation/gait_estimate.hpp"
#include "model/gait_model.hpp"
#include "estimation/measurement_model.hpp"
#include "estimation/slsqp_solver.hpp"
#include "estimation/sensed_events.hpp"
#include "estimation/window_problem.hpp"

namespace gaitcast {

/// Why a sample was not used; the estimator counts these, callers should too.
enum class SampleVerdict : std::uint8_t {
  Accepted = 0,
  NonFinite = 1,          ///< a channel marked valid holds NaN/Inf
  TimeNotIncreasing = 2,  ///< t <= previous sample's t (duplicate or out of order)
  NoValidChannel = 3,     ///< every validity bit is clear
};
const char* to_string(SampleVerdict v);

class GaitEstimator {
 public:
  /// Throws std::invalid_argument on a bad config (naming the key) or a null model.
  GaitEstimator(std::shared_ptr<const GaitModel> model, const EstimatorConfig& cfg);
  ~GaitEstimator();
  GaitEstimator(const GaitEstimator&) = delete;
  GaitEstimator& operator=(const GaitEstimator&) = delete;

  /// Uses one measurement (eq. 27) and runs one MHE step; returns why it was refused otherwise.
  SampleVerdict step(const VelocitySample& sample);
  /// Uses a sensed event (paper §VI): the leg's phase at ev.t_s equals the event's phase (0 for
  /// IC, eq. 35 plus the subject's offset G9 otherwise) modulo 1. Linear in the state, so it is
  /// absorbed into the arrival cost exactly (process noise over the window ignored). Screened
  /// and gated first (G8); every verdict is counted (events_counted()).
  EventVerdict observe_event(const EventObservation& ev);
  /// Forgets everything (back to WaitingForData).
  void reset();
  /// Skips the start-up: tracking begins from a known belief (mean, cov) of the state at t_s
  /// (e.g. a restarted service resuming a persisted estimate, or tests). Throws on bad sizes.
  void start_from(double t_s, const Eigen::VectorXd& mean, const Eigen::MatrixXd& cov);

  const GaitEstimate& estimate() const { return est_; }
  const GaitModel& model() const { return *model_; }
  const EstimatorConfig& config() const { return cfg_; }
  /// Lower/upper bounds of the state (eq. 22–24): s_l is unbounded.
  const Eigen::VectorXd& lower_bounds() const { return lower_; }
  const Eigen::VectorXd& upper_bounds() const { return upper_; }
  std::uint64_t rejected(SampleVerdict v) const { return rejected_[static_cast<int>(v)]; }
  /// Sensed events with this verdict since the subject started.
  std::uint64_t events_counted(EventVerdict v) const { return sensed_.counted(v); }
  std::uint64_t events_rejected() const;
  /// G9/G42: the events behind each leg's timing offset of a kind (GaitEstimate::event_phase_offset).
  int timing_events(Leg leg, GaitEvent ev) const { return sensed_.timing_events(leg, ev); }
  /// G17: events counted NotTracking when they came and used at the next lock-on.
  std::uint64_t events_fused_at_lock_on() const { return sensed_.fused_at_lock_on(); }

  /// The condensed window cost at x for the current window (for gradient checks).
  double window_cost(const Eigen::VectorXd& x, Eigen::VectorXd* grad);

 private:
  SampleVerdict check(const VelocitySample& s) const;
  void start_initialization(bool diverged);
  void initialize_from_buffer();
  void track(const VelocitySample& s);
  void solve_window();
  void update_conformance(const VelocitySample& s);
  void publish_current(double t);
  void absorb_leaving_sample();
  EventVerdict fuse_event(const EventObservation& ev);
  void publish_sensed();
  void fuse_held_events();  // G17
  void note_forecasts();
  double measurement_variance(double v) const;
  double grid_cost(double s0, double v, double ds) const;

  std::shared_ptr<const GaitModel> model_;
  EstimatorConfig cfg_;
  MeasurementModel mm_;
  int n_;
  Eigen::VectorXd lower_, upper_;

  // Window (oldest first) and the start-up buffer.
  std::vector<VelocitySample> window_;
  std::vector<VelocitySample> init_buffer_;  // the last init_window_s of samples, always kept

  ArrivalCost arrival_;
  WindowData wd_;
  CondensedProblem condensed_;
  FullProblem full_;
  SlsqpSolver solver_;                                   // condensed, n variables
  std::vector<std::unique_ptr<SlsqpSolver>> full_solvers_;  // full, by window fill

  Eigen::VectorXd xhat_;   // condensed: state at the oldest sample; full: unused
  Eigen::VectorXd Xhat_;   // full: [x_0 .. x_K]
  bool have_solution_ = false;
  bool have_scaling_ = false;  // H_ holds a Gauss–Newton Hessian usable for variable scaling
  // Gauss–Newton Hessian of the condensed window cost (its LDLT), for variable scaling and
  // the arrival-cost update; the full formulation's own Hessian; scratch for propagation.
  Eigen::MatrixXd H_, H_full_, P_ref_, Q_, scratch_;
  Eigen::LDLT<Eigen::MatrixXd> H_ldlt_;
  Eigen::VectorXd xpred_, scale_;
  /// The buffers of the NIS of a new sample (update_conformance), sized at construction.
  struct NisWorkspace {
    Eigen::VectorXd x_pred;            // state propagated to the sample
    Eigen::MatrixXd P_pred;            // its covariance
    Eigen::MatrixXd C;                 // measurement Jacobian at x_pred (invalid channels zeroed)
    Eigen::MatrixXd PCt;               // P_pred C^T
    Eigen::MatrixXd S;                 // innovation covariance C P_pred C^T + R
    Eigen::LDLT<Eigen::MatrixXd> S_ldlt;
    Eigen::VectorXd S_inv_innovation;
    Vector6 z_pred, innovation;
  };
  NisWorkspace nis_ws_;
  ConformanceMonitor conformance_;
  int solver_failures_ = 0;
  double last_t_ = 0.0;
  bool have_last_ = false;
  bool pending_reinit_ = false, pending_diverged_ = false;
  double model_velocity_rms_ = 0.0;  // mean gait at the mean stride time, for "is walking"
  Eigen::MatrixXd I_n_;
  MeasurementModel::Projection mean_projection_{};
  SensedEventTracker sensed_;

  GaitEstimate est_;
  std::uint64_t rejected_[4] = {0, 0, 0, 0};
};

}  // namespace gaitcast

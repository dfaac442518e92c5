#pragma once
/// @file conformance_monitor.hpp
/// @brief Whether a subject's measurements still follow the model (paper §VI), from the NIS of
/// each new sample: the windowed NIS per dof, the subject's own NIS level (relative limit, G5),
/// the adaptive process noise and the variance scale it reports (G6), and when to re-initialize.
///
/// Three small state machines on one input, kept apart from the estimator so each can be tested
/// on a NIS sequence alone (tests/unit/test_conformance_monitor.cpp). Allocates only at construction.

#include <vector>

#include "estimation/estimator_config.hpp"

namespace gaitcast {

struct ConformanceVerdict {
  double nis_window_per_dof = 0.0;  ///< mean NIS per dof over the last nis_window samples
  bool conforming = true;           ///< within the fixed or the subject's relative limit (G5)
  bool adapting = false;            ///< process noise boosted by adapt_q_factor (G6)
  double variance_scale = 1.0;      ///< the subject's NIS level, widening every predicted σ (G6)
  bool diverged = false;            ///< divergence_steps non-conforming steps in a row: re-initialize
};

class ConformanceMonitor {
 public:
  explicit ConformanceMonitor(const EstimatorConfig& cfg);

  /// One sample's NIS with its degrees of freedom, tau seconds after the previous one.
  ConformanceVerdict update(double nis, int dof, double tau);

  /// A new subject: its levels are unknown again.
  void forget_subject();
  /// A re-initialization of the same subject: the window and the baseline of the adaptive noise
  /// start again; the subject's own level f (G5) is kept.
  void restart();
  /// Lock-on after the start-up: a fresh NIS window, nothing else.
  void restart_window();

  /// The subject's own NIS level f of G5 (0 = not yet known).
  double subject_level() const { return fit_level_; }

 private:
  EstimatorConfig cfg_;
  std::vector<double> nis_ring_;
  std::vector<int> dof_ring_;
  int pos_ = 0, count_ = 0;
  int nonconforming_steps_ = 0;
  double nis_baseline_ = 0.0;  // slow average of the windowed NIS per dof (0 = not yet known)
  double adapting_s_ = 0.0;    // how long the boost has been on without a break
  double fit_level_ = 0.0;     // f of G5
};

}  // namespace gaitcast

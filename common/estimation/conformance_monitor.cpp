// The conformance statistic and what follows from it (docs/method.md G5, G6).
#include "estimation/conformance_monitor.hpp"

#include <algorithm>

namespace gaitcast {

ConformanceMonitor::ConformanceMonitor(const EstimatorConfig& cfg)
    : cfg_(cfg),
      nis_ring_(static_cast<std::size_t>(cfg.nis_window), 0.0),
      dof_ring_(static_cast<std::size_t>(cfg.nis_window), 0) {}

ConformanceVerdict ConformanceMonitor::update(double nis, int dof, double tau) {
  tau = std::max(tau, 0.0);
  ConformanceVerdict out;
  const auto k = static_cast<std::size_t>(pos_);
  nis_ring_[k] = nis;
  dof_ring_[k] = dof;
  pos_ = (pos_ + 1) % cfg_.nis_window;
  count_ = std::min(count_ + 1, cfg_.nis_window);
  double sum = 0.0;
  int dofs = 0;
  for (int i = 0; i < count_; ++i) {
    sum += nis_ring_[static_cast<std::size_t>(i)];
    dofs += dof_ring_[static_cast<std::size_t>(i)];
  }
  const double nisw = dofs > 0 ? sum / dofs : 0.0;
  const bool full = count_ == cfg_.nis_window;
  out.nis_window_per_dof = nisw;

  // G5: against the subject's own level f, capped; f learns from full, conforming windows only.
  const double limit = cfg_.divergence_nis_per_dof;
  out.conforming = nisw <= std::max(limit, cfg_.divergence_ratio * std::min(fit_level_, limit));
  if (out.conforming && full) {
    if (fit_level_ <= 0.0) {
      fit_level_ = std::min(nisw, limit / cfg_.divergence_ratio);
    } else {
      fit_level_ += std::min(1.0, tau / cfg_.adapt_baseline_s) * (nisw - fit_level_);
    }
  }

  // G6: adaptive process noise against the slow baseline, which is also the variance scale.
  if (full && nis_baseline_ <= 0.0) nis_baseline_ = nisw;  // the first full window
  bool adapting = nis_baseline_ > 0.0 && nisw > cfg_.adapt_nis_per_dof && nisw > cfg_.adapt_ratio * nis_baseline_;
  adapting_s_ = adapting ? adapting_s_ + tau : 0.0;
  if (adapting && adapting_s_ > cfg_.adapt_max_s) {
    // Still high after adapt_max_s: a lasting change of level, not a transient; it is the new baseline.
    nis_baseline_ = nisw;
    adapting_s_ = 0.0;
    adapting = false;
  }
  if (nis_baseline_ > 0.0 && !adapting) {
    nis_baseline_ += std::min(1.0, tau / cfg_.adapt_baseline_s) * (nisw - nis_baseline_);
  }
  out.adapting = adapting;
  out.variance_scale = std::clamp(nis_baseline_ > 0.0 ? nis_baseline_ : nisw, 1.0, cfg_.max_variance_scale);

  nonconforming_steps_ = out.conforming ? 0 : nonconforming_steps_ + 1;
  out.diverged = nonconforming_steps_ >= cfg_.divergence_steps;
  return out;
}

void ConformanceMonitor::forget_subject() {
  restart();
  fit_level_ = 0.0;
}

void ConformanceMonitor::restart() {
  restart_window();
  nis_baseline_ = 0.0;
  adapting_s_ = 0.0;
}

void ConformanceMonitor::restart_window() {
  pos_ = count_ = 0;
  nonconforming_steps_ = 0;
}

}  // namespace gaitcast

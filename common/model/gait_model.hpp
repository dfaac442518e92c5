#pragma once
/// @file gait_model.hpp
/// @brief The learned continuous probabilistic gait model of paper §IV-A, eq. (12)–(15):
///   y(s) = H(s) x* + b(s) + eps,   x* ~ N(0, I_m),   eps ~ N(0, sigma^2 W^-1 W^-T)
/// for one leg, where the first three rows are the normalized joint velocities
/// q~_j(s) = T qdot_j (eq. 1, rad per stride) of hip, knee, ankle as Fourier series in s
/// (eq. 11), and the last three are the normalized event timings s_FF, s_HO, s_TO (eq. 35).
///
/// The model is immutable after construction and shared read-only by every estimator
/// (one model, many subjects). Evaluation allocates nothing.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "model/fourier.hpp"
#include "vocabulary/gait_types.hpp"

namespace gaitcast {

struct ModelHyperparameters {
  int points = 50;    ///< d: discretization points per joint (Table II)
  int modes = 10;     ///< m: latent dimension (Table II)
  int harmonics = 8;  ///< K: Fourier harmonics (chosen from the data by default)
  std::array<double, kModelEvents> event_weight{50.0, 50.0, 50.0};  ///< w_FF, w_HO, w_TO (Table II)
};

/// A model personalized by `gaitcast adapt` (docs/method.md G40): which model it started from.
struct ModelAdaptation {
  std::string base_model;         ///< path of the generic model as given
  std::string base_model_sha256;  ///< of the generic model file
  double prior_strides = 0.0;     ///< n0 of eq. G40
  int strides = 0;                ///< the person's strides used (also in files[].strides)
  bool recenter_latent = true;
  double base_sigma2 = 0.0;
  int base_subjects = 0, base_strides_used = 0;
  std::string created_utc;
};

/// Where a model came from: enough to reproduce or audit it.
struct ModelProvenance {
  struct File {
    std::string path;
    std::string sha256;
    int strides = 0;
  };
  std::vector<File> files;
  int subjects = 0;
  int strides_used = 0;
  int strides_missing_ff = 0;
  int strides_missing_ho = 0;
  int strides_missing_to = 0;
  std::map<std::string, int> strides_rejected;  ///< reason -> count
  std::map<std::string, int> files_rejected;    ///< path -> 1 (reason in the training report)
  std::string solver;                            ///< "closed-form" or "em-missing"
  std::string created_utc;
  std::string tool_version;
  double filter_cutoff_hz = 0.0;
  int filter_order = 0;
  /// Set only for adapted models; `files` then lists the person's trials.
  std::optional<ModelAdaptation> adapted_from;
};

/// Statistics of the training set that bound how far the model should extrapolate.
struct ModelTrainingStats {
  double stride_time_min_s = 0.0, stride_time_max_s = 0.0, stride_time_mean_s = 0.0;
  double phase_offset_mean = 0.5, phase_offset_min = 0.5, phase_offset_max = 0.5;  ///< s_l - s_r at IC
  Eigen::VectorXd latent_min, latent_max;  ///< per mode, over training strides (m)
  Eigen::VectorXd explained_variance;      ///< per mode fraction of total variance (m)
  double fourier_fit_rel_rms = 0.0;        ///< Fourier fit residual / signal RMS of [H b]
  double total_variance = 0.0;             ///< trace of the weighted stride covariance (PPCA input)
};

/// Factors on the predicted standard deviations, learned by cross-validation on the training
/// subjects so that 95 % intervals cover 95 % on people the model did not see (docs/method.md
/// G10). All 1 (and folds 0) for an uncalibrated model.
struct UncertaintyCalibration {
  double angle = 1.0, velocity = 1.0;
  std::array<double, kEvents> event{1.0, 1.0, 1.0, 1.0};  ///< IC, FF, HO, TO
  int folds = 0;                 ///< cross-validation folds used; 0 = not calibrated
  double target = 0.95;          ///< interval coverage the factors aim at
  std::int64_t samples = 0;      ///< held-out predictions behind the factors
  std::string event_folds;       ///< what the event factors' folds held out: "subject" or "data set" (G14)
  std::string event_sensor;      ///< the simulated foot sensor the folds ran with; empty = none (G14)
  bool calibrated() const { return folds > 0; }
};

/// One person's event timing, learned from their calibration walk (docs/method.md G42): per leg
/// and kind, where their recorded event falls in the model's phase (G9's offsets, cycles), and how
/// many events it rests on. Only a personal model (`gaitcast adapt`) has it; zero otherwise.
struct SubjectTiming {
  std::array<std::array<double, kEvents>, kLegs> offset{};  ///< [L, R][IC, FF, HO, TO]
  std::array<std::array<int, kEvents>, kLegs> events{};
  bool known() const {
    for (const auto& leg : events)
      for (int n : leg)
        if (n > 0) return true;
    return false;
  }
};

class GaitModel {
 public:
  GaitModel() = default;
  /// @param joint_coefficients (2K) x 3(m+1): block j (hip, knee, ankle) has the m mode columns
  ///        of H_j then the mean b_j, Fourier coefficients in FourierBasis order.
  /// @param event_modes 3 x m unweighted event rows H_ev (eq. 35: s_ev = H_ev x* + b_ev).
  /// Throws std::invalid_argument on inconsistent sizes or non-finite values.
  GaitModel(ModelHyperparameters hyper, Eigen::MatrixXd joint_coefficients, Eigen::MatrixXd event_modes,
            Eigen::Vector3d event_mean, std::array<bool, kModelEvents> event_available, double sigma2,
            ModelTrainingStats stats, ModelProvenance provenance);

  int modes() const { return hyper_.modes; }
  int harmonics() const { return hyper_.harmonics; }
  const ModelHyperparameters& hyperparameters() const { return hyper_; }
  const FourierBasis& basis() const { return basis_; }
  const ModelTrainingStats& stats() const { return stats_; }
  const ModelProvenance& provenance() const { return provenance_; }

  /// PPCA residual variance sigma^2. Velocity rows have weight 1, so the normalized velocity
  /// noise is sigma^2 and the measured velocity noise is v^2 sigma^2 (eq. 28, 30).
  double sigma2() const { return sigma2_; }
  /// Variance of the model noise on event timing s_ev: sigma^2 / w_ev^2 (eq. 14).
  double event_noise_variance(GaitEvent ev) const;

  /// (2K) x 3(m+1) Fourier coefficients of all joints (see constructor).
  const Eigen::MatrixXd& joint_coefficients() const { return coef_; }

  /// Row d^p/ds^p [H_j(s) | b_j(s)] for the three joints into `out`, a 1 x 3(m+1) row
  /// (joint j's block at j(m+1)). Order p in [-1, 3], -1 = antiderivative. No allocation.
  void joint_rows(double s, int order, double* out) const;

  /// Normalized joint velocity f_j(s) = H_j(s) x* + b_j(s) (or its p-th s-derivative).
  double joint_value(Joint j, double s, int order, const Eigen::Ref<const Eigen::VectorXd>& xstar) const;

  /// eq. (35): normalized event time s_ev = H_ev x* + b_ev for FF/HO/TO; 0 for IC.
  double event_phase(GaitEvent ev, const Eigen::Ref<const Eigen::VectorXd>& xstar) const;
  /// d s_ev / d x* (m); zero for IC.
  Eigen::RowVectorXd event_phase_gradient(GaitEvent ev) const;
  bool has_event(GaitEvent ev) const;
  double mean_event_phase(GaitEvent ev) const;

  /// A mean-only copy (m = 0) for the paper's baseline comparison (Fig. 7); uncalibrated.
  GaitModel mean_only() const;
  const UncertaintyCalibration& calibration() const { return calibration_; }
  /// A copy with these factors (G10). Throws std::invalid_argument on a factor outside (0, 100].
  GaitModel with_calibration(const UncertaintyCalibration& c) const;
  const SubjectTiming& subject_timing() const { return subject_timing_; }
  /// A copy with this person's timing (G42). Throws std::invalid_argument on |offset| > 0.5
  /// cycles, a negative or huge count, or a count for a kind the model has no timing of.
  GaitModel with_subject_timing(const SubjectTiming& t) const;

  const Eigen::MatrixXd& event_modes() const { return event_H_; }
  const Eigen::Vector3d& event_mean() const { return event_b_; }
  const std::array<bool, kModelEvents>& event_available() const { return event_available_; }

 private:
  ModelHyperparameters hyper_;
  FourierBasis basis_{1};
  Eigen::MatrixXd coef_;
  Eigen::MatrixXd event_H_;
  Eigen::Vector3d event_b_ = Eigen::Vector3d::Zero();
  std::array<bool, kModelEvents> event_available_{false, false, false};
  double sigma2_ = 1.0;
  ModelTrainingStats stats_;
  ModelProvenance provenance_;
  UncertaintyCalibration calibration_;
  SubjectTiming subject_timing_;
};

}  // namespace gaitcast

#pragma once
/// @file training.hpp
/// @brief The offline learning phase (paper §IV-A): dataset -> stride vectors (eq. 1–5) ->
/// PPCA (eq. 6–7) -> Fourier model (eq. 11–15).

#include <functional>
#include <map>
#include <string>

#include "data/preprocess.hpp"
#include "data/trial_io.hpp"
#include "model/gait_model.hpp"

namespace gaitcast {

struct TrainingConfig {
  int points = 50;            ///< d (Table II); >= 8
  int modes = 10;             ///< m (Table II); 0 = mean-only model
  int harmonics = 0;          ///< K; 0 = choose from the data (smallest K meeting the threshold)
  double harmonic_threshold = 0.02;  ///< auto K: relative RMS residual of the Fourier fit of [H b]
  std::array<double, kModelEvents> event_weight{50.0, 50.0, 50.0};  ///< w_FF, w_HO, w_TO (Table II)
  FilterConfig filter;
  StrideConfig strides;
};

struct TrainingReport {
  int trials = 0;
  int subjects = 0;
  int strides_left = 0;
  int strides_right = 0;
  SegmentationReport segmentation;
  std::map<std::string, std::string> trials_rejected;  ///< trial name -> why it could not be used
  int missing_ff = 0, missing_ho = 0, missing_to = 0;
  bool used_em = false;
  int em_iterations = 0;
  bool em_converged = true;
  int harmonics = 0;
  double fourier_fit_rel_rms = 0.0;
  std::string summary() const;
};

/// Stride matrix of eq. (3)–(5): one row per stride, columns [q~_h(s_1..s_d) q~_k(..) q~_a(..)
/// w_FF s_FF, w_HO s_HO, w_TO s_TO]; NaN marks an event the stride lacks.
struct StrideMatrix {
  Eigen::MatrixXd Y;
  std::vector<Stride> strides;
};

using ProgressFn = std::function<void(const std::string&)>;

/// Builds the weighted stride vectors of every usable stride of the dataset.
StrideMatrix build_stride_matrix(const Dataset& data, const TrainingConfig& cfg, TrainingReport& report,
                                 const ProgressFn& progress = {});

/// Learns the model. Throws std::invalid_argument on bad config (naming the field) and
/// std::runtime_error when the data cannot support it (e.g. fewer strides than modes + 2).
/// The current time as ISO 8601 UTC ("2026-12-18T12:00:00Z"), for model provenance.
std::string utc_now();

GaitModel train_model(const Dataset& data, const TrainingConfig& cfg, TrainingReport* report = nullptr,
                      const ProgressFn& progress = {});

/// The stride-vector settings a model was trained with (d, event weights, filter from its
/// provenance; default segmentation), so new strides are built exactly like its training set.
TrainingConfig training_config_of(const GaitModel& model);

/// Checks a config, naming the first bad field; throws std::invalid_argument.
void validate(const TrainingConfig& cfg);

}  // namespace gaitcast

#pragma once
/// @file adaptation.hpp
/// @brief Offline personalization (docs/method.md G40): a generic gait model adapted to one
/// person from a few of their strides, by a MAP update of the model mean with the generic model
/// as the prior. The strides are built exactly as training builds them (build_stride_matrix
/// with the model's own d, event weights and filter), H is kept, sigma^2 never decreases.

#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "data/trial_io.hpp"
#include "model/gait_model.hpp"
#include "learning/training.hpp"

namespace gaitcast {

/// Input the adaptation cannot use (no strides, another joint layout, a model that does not
/// describe this data): the CLI reports it and exits 2.
class AdaptationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct AdaptationConfig {
  /// n0: prior strength of the generic model, in strides (G40). 0 = the person's strides alone.
  double prior_strides = 10.0;
  /// G40b: also move the latent mean (sum of E[x*_i]) into b, so the estimator's x* ~ N(0, I)
  /// prior is centred on the person. false = eq. G40a only (b moves outside span(H)).
  bool recenter_latent = true;
  /// G41: per joint, the person's mean stride velocity must correlate with the model mean at
  /// least this much; below it the data is taken for another sign convention or joint layout.
  /// 0: a flipped sign gives about -0.9, while a real but unusual gait stays positive (very
  /// slow treadmill walking against a cmu-walk model: ankle 0.06, hip 0.80, knee 0.72).
  /// -1 turns G41 off (both its tests).
  double min_joint_correlation = 0.0;
  StrideConfig strides;  ///< segmentation, as in training
};

struct AdaptationReport {
  int trials = 0;
  int strides_left = 0, strides_right = 0;
  SegmentationReport segmentation;
  std::map<std::string, std::string> trials_rejected;  ///< trial name -> why
  int missing_ff = 0, missing_ho = 0, missing_to = 0;
  std::array<double, kJointsPerLeg> joint_correlation{};     ///< G41 check values
  std::array<double, kJointsPerLeg> mean_shift_rms{};        ///< RMS change of b_j(s), rad/stride
  std::array<double, kModelEvents> event_mean_before{}, event_mean_after{};
  double sigma2_before = 0, sigma2_data = 0, sigma2_after = 0;
  int strides() const { return strides_left + strides_right; }
  std::string summary() const;
};

/// Which model was adapted: recorded in the adapted model's provenance.
struct BaseModelInfo {
  std::string path;    ///< as given (may be empty for an in-memory model)
  std::string sha256;  ///< of the file; of model_to_json() when there is no file
};

/// Adapts `generic` to the person whose trials are in `person`. Throws AdaptationError on
/// unusable input (see above) and std::invalid_argument on a bad config.
GaitModel adapt_model(const GaitModel& generic, const BaseModelInfo& base, const Dataset& person,
                      const AdaptationConfig& cfg, AdaptationReport* report = nullptr);

/// The first `seconds` of a trial (angles and events), for calibration from the start of a
/// walk. Throws AdaptationError when fewer than 2 samples remain.
Trial trial_head(const Trial& trial, double seconds);

/// Checks a config; throws std::invalid_argument naming the field.
void validate(const AdaptationConfig& cfg);

}  // namespace gaitcast

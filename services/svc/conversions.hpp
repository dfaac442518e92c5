#pragma once
/// @file conversions.hpp
/// @brief Paired to_msg()/from_msg() between the IDL types and the core library's types.
/// from_msg() is where bad samples are refused: it returns the Reason instead of converting.
///
/// Time: the core works in double seconds; the wire in int64 ns. A service maps stamp_ns to
/// t_s = (stamp_ns - origin_ns) * 1e-9 with a per-subject origin (the first accepted sample),
/// so seconds stay small and exact differences of integer ns carry over.

#include <cstdint>
#include <optional>
#include <string>

#include <gaitcast.h>

#include "svc/reject_reason.hpp"
#include "estimation/gait_estimate.hpp"
#include "estimation/predictor.hpp"
#include "estimation/sensed_events.hpp"

namespace gaitcast::svc {

/// A checked JointState, in core types.
struct JointInput {
  VelocitySample velocity;        ///< t_s from the caller's origin
  Vector6 angle_rad = Vector6::Zero();
  std::uint8_t angle_valid = 0;   ///< bit c: channel c's angle is usable
};

/// Refuses an empty id, no valid velocity channel, and NaN/Inf in any value marked valid.
std::optional<Reason> from_msg(const msg::JointState& m, std::int64_t origin_ns, JointInput& out);

/// Bit c set when flags[c] is true.
std::uint8_t to_mask(const std::array<bool, 6>& flags);
void from_mask(std::uint8_t mask, std::array<bool, 6>& flags);

msg::EstimatorMode to_msg(EstimatorMode mode);
EstimatorMode from_msg(msg::EstimatorMode mode);
/// Core outcome -> wire outcome (table in idl/gaitcast.idl); INITIALIZING while not tracking.
msg::SolverStatus to_msg(SolverStatus status, EstimatorMode mode);

/// The GaitState fields that do not come from the estimate itself.
struct StateMeta {
  std::uint64_t seq = 0;
  std::uint64_t joint_seq = 0;
  std::int64_t stamp_ns = 0;
  std::int64_t wall_stamp_ns = 0;
  std::int64_t joint_publish_mono_ns = 0;
  std::int64_t compute_ns = 0;
  bool bridging_gap = false;
};

/// Fills every estimate-derived member of `out` (subject_id, model_id and publish_mono_ns are
/// the caller's). Reuses out's sequences: no allocation once they have grown.
void to_msg(const GaitEstimate& est, const Vector6& angle_rad, std::uint8_t angle_valid,
            const StateMeta& meta, msg::GaitState& out);

/// Refuses sequence lengths that do not fit a model with `modes` latent modes, NaN/Inf and
/// unknown enum values. est.t_s is set to 0: the state's own time (callers keep stamp_ns).
std::optional<Reason> from_msg(const msg::GaitState& m, int modes, GaitEstimate& est,
                               Vector6& angle_rad, std::uint8_t& angle_valid);

/// A sensed gait event in core types: t_s = (stamp_ns - origin_ns) s, on the subject's joint
/// clock. Refuses an empty subject id (kBadId) and leg/event values outside the IDL enums
/// (kEventMalformed); NaN/Inf or out-of-range confidence is left to the estimator's screening
/// (G8), which counts it under its own verdict.
std::optional<Reason> from_msg(const msg::SensedGaitEvent& m, std::int64_t origin_ns, EventObservation& out);
/// A sensor's report for `subject_id` (the caller has checked the id's length).
void to_msg(const std::string& subject_id, const std::string& source_id, std::int64_t stamp_ns, Leg leg,
            GaitEvent event, double confidence, msg::SensedGaitEvent& out);

/// True when the state may be used for predictions (tracking, or bridging a gap).
bool usable(const msg::GaitState& m);

/// Both legs' event timings and phases into out.legs(); `stamp_ns` is the state's stamp.
void to_msg(const EventPrediction& events, const GaitEstimate& est, std::int64_t stamp_ns,
            msg::GaitEvents& out);
/// All legs' events marked unavailable (no usable estimate).
void clear_events(msg::GaitEvents& out);

/// One horizon: the SIGNAL_* bits of `signal_mask` are filled, the rest 0; channels whose
/// angle is not valid get angle and angle_std 0.
void to_msg(const HorizonPrediction& p, std::uint32_t signal_mask, std::int64_t state_stamp_ns,
            std::uint8_t angle_valid, msg::HorizonPrediction& out);

}  // namespace gaitcast::svc

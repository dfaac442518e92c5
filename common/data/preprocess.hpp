#pragma once
/// @file preprocess.hpp
/// @brief Zero-lag filtering, differentiation and IC->IC stride segmentation of trials.
///
/// Training (paper §IV-A) models joint *velocities*; validation (§V) compares predicted angles,
/// velocities, accelerations and jerks with the same quantities derived from recorded angles.
/// Both use compute_kinematics() so that "measured" means the same thing everywhere.

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "data/trial.hpp"

namespace gaitcast {

/// Zero-lag low-pass: a digital Butterworth filter of `order`, designed by the bilinear transform
/// with the cutoff prewarped (so the digital -3 dB point is exactly cutoff_hz) and run as
/// second-order sections, applied forward and backward (filtfilt). The magnitude response is
/// squared, |H(f)|^2 = 1 / (1 + (tan(pi f/rate) / tan(pi cutoff/rate))^(2 order)): the effective
/// order doubles, the combined gain at cutoff_hz is 0.5 (-6 dB) and the phase lag is zero. Edges are padded by odd reflection
/// (x_pad = 2 x_edge - x_mirrored; keeps value and slope continuous) over
/// max(3 x the filter length = 3 (order + 1), three cutoff periods = 3 rate/cutoff) samples, at
/// most samples - 1, and each pass starts in the filter's steady state for its first padded
/// sample, so start-up transients have decayed before the data begin. Needs more than
/// 3 (order + 1) samples.
/// Derivatives are central differences of the filtered signal (one-sided at the ends).
/// Defaults suit 100–200 Hz motion capture of walking: 8 Hz per pass puts the combined -3 dB
/// point at 6.4 Hz (0.80 x cutoff for order 2), next to the usual 6 Hz for gait kinematics, without
/// eating the knee's 3–5 Hz harmonics that accelerations and jerks are made of (6 Hz per pass
/// would lose 16 % at 4 Hz). With them, at 100–200 Hz: 1 Hz loses 0.02 % of its amplitude, 2 Hz
/// 0.4 %, 3 Hz 1.9 %, 4 Hz 5.9 %, and 30 Hz is cut by 48–58 dB.
struct FilterConfig {
  double cutoff_hz = 8.0;  ///< -3 dB of the single pass; range (0, rate/2)
  int order = 2;           ///< per pass; 1..4
};

/// Angles and their first three time derivatives, all filtered the same way.
struct Kinematics {
  ChannelMatrix angle_rad;      ///< filtered angles
  ChannelMatrix velocity;       ///< rad/s
  ChannelMatrix acceleration;   ///< rad/s^2
  ChannelMatrix jerk;           ///< rad/s^3
};

/// Filters a (samples x channels) signal with the zero-lag low-pass. Throws std::invalid_argument
/// on bad config (naming the field) or too few samples.
Eigen::MatrixXd zero_lag_lowpass(const Eigen::MatrixXd& x, double rate_hz, const FilterConfig& cfg);
/// d/dt by central differences (one-sided first order at the ends).
Eigen::MatrixXd differentiate(const Eigen::MatrixXd& x, double rate_hz);
Kinematics compute_kinematics(const Trial& trial, const FilterConfig& cfg = {});

struct StrideConfig {
  double min_stride_s = 0.6;  ///< shortest plausible stride time (IC to IC)
  double max_stride_s = 4.0;  ///< longest plausible stride time (very slow walking: 2.7-3.6 s)
  /// Reject a stride that lacks FF, HO or TO although the trial has that event on that leg
  /// elsewhere (detection failed there). Data without FF/HO at all keeps its strides, with
  /// s_ff/s_ho absent.
  bool reject_missing_events = true;
};

/// One stride of one leg, IC at t_start_s to the next IC of the same leg at t_end_s.
/// Event timings are normalized to the stride: s = (t - t_start) / (t_end - t_start).
struct Stride {
  std::size_t trial_index = 0;  ///< index in the dataset's trial list
  Leg leg = Leg::Left;
  double t_start_s = 0.0;
  double t_end_s = 0.0;
  std::optional<double> s_ff, s_ho, s_to;  ///< absent when the data has no such event
  double stride_time_s() const { return t_end_s - t_start_s; }
};

/// Rejection reasons (keys of SegmentationReport::rejected). A stride gets the first that applies.
inline constexpr const char* kRejectStrideTime = "stride time out of range";
inline constexpr const char* kRejectDuplicateEvent = "duplicate event within stride";
inline constexpr const char* kRejectEventOrder = "events out of order (need FF < HO < TO)";
inline constexpr const char* kRejectMissingEvent = "missing event within stride";

/// Why a candidate stride was not used; counted, never silent. candidates = used + sum(rejected).
struct SegmentationReport {
  int candidates = 0;
  int used = 0;
  std::map<std::string, int> rejected;  ///< reason -> count, e.g. "stride time out of range"
  void merge(const SegmentationReport& other);
  int rejected_total() const;
};

/// Splits a trial into IC->IC strides per leg and rejects implausible ones: stride time outside
/// [min,max]; more than one FF/HO/TO inside; events out of order (need FF < HO < TO when present);
/// optionally a missing event (see StrideConfig). A stride owns the events of its leg in
/// [t_start, t_end). Strides are returned left leg first, then right, each in time order; the
/// report is added to (not reset), so one report can collect a whole dataset. Throws
/// std::invalid_argument on a bad StrideConfig.
std::vector<Stride> segment_strides(const Trial& trial, std::size_t trial_index, const StrideConfig& cfg,
                                    SegmentationReport& report);

}  // namespace gaitcast

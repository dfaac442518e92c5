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

/// Zero-lag low-pass: a Butterworth filter of `order` run forward and backward (filtfilt), so
/// the effective order doubles and the phase lag is zero. Edges are padded by odd reflection
/// (3x the filter length) to suppress start-up transients. Derivatives are central differences
/// of the filtered signal (one-sided at the ends). Defaults suit 100–200 Hz motion capture
/// of walking (gait kinematics have little power above ~6 Hz).
struct FilterConfig {
  double cutoff_hz = 6.0;  ///< -3 dB of the single pass; range (0, rate/2)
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
  double max_stride_s = 2.5;  ///< longest plausible stride time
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

/// Why a candidate stride was not used; counted, never silent.
struct SegmentationReport {
  int candidates = 0;
  int used = 0;
  std::map<std::string, int> rejected;  ///< reason -> count, e.g. "stride time out of range"
  void merge(const SegmentationReport& other);
};

/// Splits a trial into IC->IC strides per leg and rejects implausible ones: stride time outside
/// [min,max]; more than one FF/HO/TO inside; events out of order (need FF < HO < TO when present).
std::vector<Stride> segment_strides(const Trial& trial, std::size_t trial_index, const StrideConfig& cfg,
                                    SegmentationReport& report);

}  // namespace gaitcast

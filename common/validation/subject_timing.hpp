#pragma once
/// @file subject_timing.hpp
/// @brief One person's event timing learned from their calibration walk (docs/method.md G42):
/// the walk runs through the estimator with its recorded events as an exact foot sensor, and
/// G9's offsets at the end are the person's. Stored in a personal model, they place this person's
/// events without a sensor.

#include "data/trial_io.hpp"
#include "model/gait_model.hpp"
#include "validation/trial_runner.hpp"

namespace gaitcast::validation {

/// Runs every trial of `walk` with `model` (estimator and filter of `run`; its event sensor is
/// replaced by the trials' own events, on time) and pools the per-trial offsets, weighted by their
/// events. Kinds no trial marks stay unknown (0 events). Throws std::invalid_argument on a bad config.
SubjectTiming learn_subject_timing(const GaitModel& model, const Dataset& walk, const TrialRunConfig& run);

}  // namespace gaitcast::validation

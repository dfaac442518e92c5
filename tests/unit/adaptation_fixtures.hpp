#pragma once
// Shared by the adaptation tests: a synthetic population, the generic model trained on it
// (once per test binary), and one subject whose gait lies outside that population.
#include <cstdio>
#include <string>

#include "data/synth.hpp"
#include "learning/adaptation.hpp"
#include "learning/training.hpp"

namespace gaitcast::adaptation_test {

/// ~15 strides (L + R) of calibration walking at the start of a walk.
constexpr double kCalibrationS = 10.5;

inline SynthConfig walk_config(double duration_s, std::uint64_t seed, const std::string& suffix) {
  SynthConfig c;
  c.duration_s = duration_s;
  c.seed = seed;
  c.trial_suffix = suffix;
  return c;
}

/// The population: random subjects with half the usual shape spread (so the model's modes
/// describe moderate deviations only).
inline SynthSubject population_subject(int i) {
  char id[16];
  std::snprintf(id, sizeof id, "pop%02d", i);
  SynthSubject s = random_subject(id, 5);
  for (double& z : s.shape_modes) z *= 0.5;
  return s;
}

/// Outside the population: modes 0 and 2 at +-3 sd shift HO by ~+0.05 and TO by ~+0.04 of the
/// stride (synth_curves.cpp kModeLoading), and a 1.3x range of motion (population 0.85-1.15).
inline SynthSubject unusual_subject() {
  SynthSubject s = random_subject("target", 5);
  s.shape_modes = {3.0, 0.0, -3.0, 0.0};
  s.amplitude_scale = 1.3;
  return s;
}

inline const GaitModel& generic_model() {
  static const GaitModel model = [] {
    Dataset pop;
    for (int i = 1; i <= 8; ++i) pop.trials.push_back(synthesize_walk(population_subject(i), walk_config(30.0, 3, "walk")).trial);
    TrainingConfig tc;
    tc.modes = 6;
    return train_model(pop, tc);
  }();
  return model;
}

}  // namespace gaitcast::adaptation_test

#pragma once
// A small, fully specified GaitModel for tests that must not depend on training.
#include <random>

#include "model/gait_model.hpp"

namespace gaitcast::testing {

inline GaitModel make_random_model(int modes, int harmonics, std::uint64_t seed = 1) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01;
  ModelHyperparameters h;
  h.modes = modes;
  h.harmonics = harmonics;
  Eigen::MatrixXd C(2 * harmonics, kJointsPerLeg * (modes + 1));
  for (Eigen::Index r = 0; r < C.rows(); ++r)
    for (Eigen::Index c = 0; c < C.cols(); ++c) {
      const int k = static_cast<int>(r % harmonics) + 1;
      const bool mean_col = (c % (modes + 1)) == modes;
      C(r, c) = n01(rng) * (mean_col ? 1.0 : 0.2) / (k * k);
    }
  Eigen::MatrixXd EH(kModelEvents, modes);
  for (Eigen::Index r = 0; r < EH.rows(); ++r)
    for (Eigen::Index c = 0; c < EH.cols(); ++c) EH(r, c) = 0.01 * n01(rng);
  ModelTrainingStats st;
  st.stride_time_min_s = 0.9;
  st.stride_time_max_s = 1.3;
  st.stride_time_mean_s = 1.1;
  st.latent_min = Eigen::VectorXd::Constant(modes, -2.5);
  st.latent_max = Eigen::VectorXd::Constant(modes, 2.5);
  st.explained_variance = Eigen::VectorXd::Constant(modes, 0.05);
  st.total_variance = 12.0;
  ModelProvenance pv;
  pv.files.push_back({"/tmp/x_1.csv", "ab", 3});
  pv.strides_rejected["stride time out of range"] = 2;
  pv.solver = "closed-form";
  pv.created_utc = "2026-01-01T00:00:00Z";
  pv.tool_version = "test";
  return GaitModel(h, C, EH, Eigen::Vector3d(0.13, 0.43, 0.63), {true, true, true}, 0.02, st, pv);
}

}  // namespace gaitcast::testing

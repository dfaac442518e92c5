// Inputs the fuzzers (tests/fuzz, docs/reliability.md) found problems with, each kept as a test
// of the specific outcome. The inputs are in tests/fuzz/regressions/<target>/, where the
// fuzz_replay_<target> tests also feed them through the fuzz target's own checks; the sanitizer
// builds (deploy/test-sanitizers) are where the undefined behaviour would show again.
#include <gtest/gtest.h>

#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "estimation/estimator.hpp"
#include "model/model_io.hpp"
#include "estimation/predictor.hpp"

namespace gaitcast {
namespace {

std::string read(const std::string& path) {
  std::ifstream in(std::string(GAITCAST_SOURCE_DIR) + "/tests/fuzz/" + path, std::ios::binary);
  EXPECT_TRUE(in) << path;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// model_json/mean_only_model_m0.json: a model with m = 0 latent modes (as `gaitcast train
// --modes 0` writes). model_from_json and model_to_json took Eigen rows of the 3 x 0 event
// matrix, which offsets its null data pointer (UBSan: "applying non-zero offset 8 to null
// pointer", model_io.cpp). Fixed: no row access when m = 0.
TEST(FuzzRegression, MeanOnlyModelLoadsAndRoundTrips) {
  const std::string text = read("regressions/model_json/mean_only_model_m0.json");
  const GaitModel m = model_from_json(text, "mean_only_model_m0.json");
  EXPECT_EQ(m.modes(), 0);
  EXPECT_EQ(m.harmonics(), 4);
  EXPECT_EQ(m.event_modes().rows(), kModelEvents);
  EXPECT_EQ(m.event_modes().cols(), 0);
  const std::string once = model_to_json(m);
  EXPECT_NE(once.find("\"modes\": []"), std::string::npos);
  EXPECT_EQ(model_to_json(model_from_json(once, "round trip")), once);
}

// model_json/provenance_count_1e300.json: a valid model whose provenance says "strides": 1e300.
// nlohmann's get<int>() converted it with a plain cast (UBSan: "1e+300 is outside the range of
// representable values of type 'int'"). Fixed: provenance counts must be integers that fit int.
TEST(FuzzRegression, ProvenanceCountsMustBeIntegersThatFitInt) {
  const std::string text = read("regressions/model_json/provenance_count_1e300.json");
  try {
    model_from_json(text, "m.json");
    FAIL() << "accepted";
  } catch (const ModelFormatError& e) {
    EXPECT_EQ(std::string(e.what()), "m.json: /provenance/files/0/strides: expected an integer");
  }
  std::string big = text;
  big.replace(big.find("1e300"), 5, "2147483648");
  try {
    model_from_json(big, "m.json");
    FAIL() << "accepted";
  } catch (const ModelFormatError& e) {
    EXPECT_EQ(std::string(e.what()), "m.json: /provenance/files/0/strides: out of the range of int");
  }
  std::string ok = text;
  ok.replace(ok.find("1e300"), 5, "2147483647");
  EXPECT_EQ(model_from_json(ok, "m.json").provenance().files.at(0).strides, 2147483647);
}

// estimator_step/huge_finite_velocity: tracking a clean walk of the model itself, one sample
// has hip_l = 1e300 rad/s, finite and marked valid, so the estimator accepts it. The estimate
// must stay finite and inside the bounds through it and after it. (Open finding for the
// estimator, docs/reliability.md: that sample makes the NIS inf and the cost NaN, fails the
// solver until it leaves the window, re-initializes, and blocks the start-up for as long as it
// stays in the start-up buffer.)
TEST(FuzzRegression, HugeFiniteVelocityKeepsTheEstimateFiniteAndBounded) {
  auto model = std::make_shared<const GaitModel>(load_model(std::string(GAITCAST_SOURCE_DIR) +
                                                            "/tests/fuzz/data/model_m4.json"));
  EstimatorConfig cfg;
  cfg.window = 10;
  GaitEstimator est(model, cfg);
  const MeasurementModel mm(*model);
  const int n = state_size(model->modes());
  const double v = 1.0 / model->stats().stride_time_mean_s;
  Eigen::VectorXd truth = Eigen::VectorXd::Zero(n);
  truth(kIdxV) = v;
  truth(kIdxSl) = 0.3;
  truth(kIdxDs) = 0.5;
  est.start_from(0.0, truth, Eigen::MatrixXd::Identity(n, n) * 1e-4);
  for (int i = 1; i <= 101; ++i) {
    VelocitySample s;
    s.t_s = i * cfg.sample_time_s;
    Eigen::VectorXd x = truth;
    x(kIdxSl) = 0.3 + v * s.t_s;
    Vector6 h;
    mm.predict(x, h);
    s.z = h;
    if (i == 61) s.z(0) = 1e300;
    ASSERT_EQ(est.step(s), SampleVerdict::Accepted) << "sample " << i;
    const GaitEstimate& e = est.estimate();
    ASSERT_TRUE(e.x.allFinite()) << "sample " << i;
    ASSERT_TRUE(e.P.allFinite()) << "sample " << i;
    for (int k = 0; k < n; ++k) {
      if (k == kIdxSl) continue;
      ASSERT_GE(e.x(k), est.lower_bounds()(k)) << "coordinate " << k << ", sample " << i;
      ASSERT_LE(e.x(k), est.upper_bounds()(k)) << "coordinate " << k << ", sample " << i;
    }
  }
}

}  // namespace
}  // namespace gaitcast

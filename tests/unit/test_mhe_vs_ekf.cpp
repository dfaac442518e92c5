// With N = 1 the MHE is an (iterated) extended Kalman filter step (paper §IV-B: "N = 1 is
// equivalent to an extended Kalman filter"). Compare against an IEKF written out here.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <memory>

#include "estimation/arrival_cost.hpp"
#include "estimation/estimator.hpp"
#include "model_fixture.hpp"
#include "model_walk.hpp"

namespace gaitcast {
namespace {

struct Ekf {
  const MeasurementModel& mm;
  const EstimatorConfig& cfg;
  double sigma2;
  Eigen::VectorXd x;
  Eigen::MatrixXd P;
  double t;
  int iterations;

  void step(const VelocitySample& s) {
    const int n = static_cast<int>(x.size());
    const double tau = s.t_s - t;
    Eigen::VectorXd xm = x;
    propagate_state(xm, tau);
    Eigen::MatrixXd Pm = P, scratch(n, n);
    propagate_covariance(cfg, tau, Pm, scratch);
    const double R = xm(kIdxV) * xm(kIdxV) * sigma2;  // eq. (30) at the prior's v
    Eigen::VectorXd xi = xm;
    Eigen::MatrixXd C(kChannels, n), K;
    Vector6 h;
    for (int it = 0; it < iterations; ++it) {
      mm.jacobian(xi, h, C);
      const Eigen::MatrixXd S = C * Pm * C.transpose() + R * Eigen::MatrixXd::Identity(6, 6);
      K = Pm * C.transpose() * S.inverse();
      xi = xm + K * (s.z - h - C * (xm - xi));
    }
    mm.jacobian(xi, h, C);
    const Eigen::MatrixXd S = C * Pm * C.transpose() + R * Eigen::MatrixXd::Identity(6, 6);
    K = Pm * C.transpose() * S.inverse();
    x = xi;
    P = (Eigen::MatrixXd::Identity(n, n) - K * C) * Pm;
    t = s.t_s;
  }
};

TEST(MheVsEkf, WindowOfOneEqualsIteratedEkf) {
  auto model = std::make_shared<GaitModel>(testing::make_random_model(4, 6, 21));
  const Eigen::VectorXd xs = Eigen::VectorXd::LinSpaced(4, -0.6, 0.6);
  const auto walk = testing::make_model_walk(*model, xs, 1.0, 100.0, [](double) { return 0.92; }, 0.2, 0.5, 0.05, 4);
  EstimatorConfig cfg;
  cfg.window = 1;
  cfg.max_evaluations = 500;
  cfg.ftol_rel = 1e-14;
  cfg.xtol_rel = 1e-12;
  cfg.adapt_q_factor = 1.0;  // the reference EKF has no adaptive noise
  cfg.velocity_noise_std = 0.0;  // ... and eq. (30)'s R only
  const int n = state_size(4);
  Eigen::VectorXd x0(n);
  x0 << 0.9, 0.2 - 0.92 * 0.01 + 0.01, 0.5, xs * 0.8;  // a slightly wrong belief
  Eigen::MatrixXd P0 = Eigen::MatrixXd::Identity(n, n) * 0.05;
  P0(kIdxV, kIdxV) = 1e-3;
  P0(kIdxSl, kIdxSl) = 1e-4;
  P0(kIdxDs, kIdxDs) = 1e-4;
  const double t0 = walk.samples[0].t_s - 0.01;

  GaitEstimator mhe(model, cfg);
  mhe.start_from(t0, x0, P0);
  const MeasurementModel mm(*model);
  Ekf iekf{mm, cfg, model->sigma2(), x0, P0, t0, 20};
  Ekf ekf{mm, cfg, model->sigma2(), x0, P0, t0, 1};
  double max_diff_iekf = 0, max_diff_ekf = 0, max_cov_diff = 0;
  for (const auto& s : walk.samples) {
    ASSERT_EQ(mhe.step(s), SampleVerdict::Accepted);
    iekf.step(s);
    ekf.step(s);
    const auto& e = mhe.estimate();
    ASSERT_TRUE(solver_ok(e.status)) << to_string(e.status);
    max_diff_iekf = std::max(max_diff_iekf, (e.x - iekf.x).cwiseAbs().maxCoeff());
    max_diff_ekf = std::max(max_diff_ekf, (e.x - ekf.x).cwiseAbs().maxCoeff());
    max_cov_diff = std::max(max_cov_diff, (e.P - iekf.P).cwiseAbs().maxCoeff() / iekf.P.cwiseAbs().maxCoeff());
  }
  EXPECT_LT(max_diff_iekf, 1e-5);
  EXPECT_LT(max_cov_diff, 1e-3);
  // One Gauss-Newton iteration (the plain EKF) is already close on this mildly nonlinear problem.
  EXPECT_LT(max_diff_ekf, 1e-2);
}

}  // namespace
}  // namespace gaitcast

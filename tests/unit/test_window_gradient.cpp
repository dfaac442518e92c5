// SLSQP trusts the gradient; a wrong one fails silently. Check both formulations' analytic
// gradients against central differences at random states, phases near 0 and 1 included.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "estimation/window_problem.hpp"
#include "model_fixture.hpp"
#include "model_walk.hpp"

namespace gaitcast {
namespace {

double numeric(WindowProblem& p, Eigen::VectorXd x, int i, double h) {
  x(i) += h;
  const double fp = p.cost(x.data(), nullptr);
  x(i) -= 2 * h;
  const double fm = p.cost(x.data(), nullptr);
  return (fp - fm) / (2 * h);
}

struct Fixture {
  GaitModel model = testing::make_random_model(6, 8, 11);
  MeasurementModel mm{model};
  EstimatorConfig cfg;
  std::vector<VelocitySample> samples;
  WindowData wd;
  Fixture() {
    const Eigen::VectorXd xs = Eigen::VectorXd::LinSpaced(6, -0.5, 0.8);
    const auto walk = testing::make_model_walk(model, xs, 0.1, 100.0, [](double) { return 0.9; }, 0.95, 0.5, 0.1);
    samples = walk.samples;
    samples[3].valid = 0x2d;  // some channels invalid
    const int n = mm.state_dim();
    wd.samples = samples.data();
    wd.count = static_cast<int>(samples.size());
    wd.t_ref = samples[0].t_s;
    wd.prior_mean = Eigen::VectorXd::Random(n) * 0.1;
    Eigen::MatrixXd A = Eigen::MatrixXd::Random(n, n);
    wd.prior_info = A * A.transpose() + Eigen::MatrixXd::Identity(n, n);
    wd.meas_weight = 30.0;
  }
};

TEST(WindowGradient, CondensedMatchesCentralDifferences) {
  Fixture f;
  CondensedProblem p(f.mm);
  p.set_data(&f.wd);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  const int n = f.mm.state_dim();
  for (double s0 : {0.0, 1.0 - 1e-6, 0.999, 0.37, 4.2}) {
    Eigen::VectorXd x(n);
    x << 0.9 + 0.2 * u(rng), s0, 0.5 + 0.04 * u(rng), Eigen::VectorXd::Random(n - 3);
    Eigen::VectorXd g(n);
    const double J = p.cost(x.data(), g.data());
    EXPECT_NEAR(J, p.cost(x.data(), nullptr), 1e-12);
    for (int i = 0; i < n; ++i) {
      const double num = numeric(p, x, i, 1e-6);
      EXPECT_NEAR(g(i), num, 1e-5 * (1.0 + std::abs(num))) << "s0=" << s0 << " i=" << i;
    }
  }
}

TEST(WindowGradient, FullMatchesCentralDifferences) {
  Fixture f;
  f.wd.count = 4;
  f.wd.t_ref = f.samples[0].t_s - 0.01;
  FullProblem p(f.mm, f.cfg, 10);
  p.set_data(&f.wd);
  const int n = f.mm.state_dim(), dim = p.dim();
  ASSERT_EQ(dim, n * 5);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1, 1);
  for (double s0 : {0.0, 1.0 - 1e-6, 0.61}) {
    Eigen::VectorXd X(dim);
    for (int k = 0; k <= 4; ++k) {
      X.segment(k * n, n) << 0.9 + 0.01 * u(rng), s0 + 0.009 * k + 1e-4 * u(rng), 0.5 + 1e-3 * u(rng),
          Eigen::VectorXd::Constant(n - 3, 0.2) + 1e-3 * Eigen::VectorXd::Random(n - 3);
    }
    Eigen::VectorXd g(dim);
    p.cost(X.data(), g.data());
    for (int i = 0; i < dim; ++i) {
      const double num = numeric(p, X, i, 1e-7);
      EXPECT_NEAR(g(i), num, 2e-5 * (1.0 + std::abs(num))) << "s0=" << s0 << " i=" << i;
    }
  }
}

TEST(WindowGradient, GaussNewtonHessianIsSymmetricPositiveDefinite) {
  Fixture f;
  CondensedProblem p(f.mm);
  p.set_data(&f.wd);
  const int n = f.mm.state_dim();
  Eigen::VectorXd x(n);
  x << 0.9, 0.3, 0.5, Eigen::VectorXd::Zero(n - 3);
  Eigen::MatrixXd H(n, n);
  p.gauss_newton(x, H);
  EXPECT_LT((H - H.transpose()).cwiseAbs().maxCoeff(), 1e-9);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(H);
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
}

}  // namespace
}  // namespace gaitcast

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "model/fourier.hpp"

namespace gaitcast {
namespace {

constexpr double kTwoPi = 6.28318530717958647692;

/// A known series f(s) = sum a_k cos(2 pi k s) + b_k sin(2 pi k s).
double series(const Eigen::VectorXd& c, int K, double s, int order) {
  FourierBasis basis(K);
  Eigen::VectorXd phi(2 * K);
  basis.eval(s, order, phi.data());
  return phi.dot(c);
}

TEST(Fourier, FitOfAKnownSeriesIsExact) {
  const int K = 5, d = 50;
  Eigen::VectorXd coeffs(2 * K);
  coeffs << 1.0, -0.5, 0.25, 0.1, -0.05, 0.3, 0.7, -0.2, 0.05, 0.02;
  Eigen::VectorXd s(d);
  Eigen::MatrixXd values(d, 1);
  for (int i = 0; i < d; ++i) {
    s(i) = static_cast<double>(i) / (d - 1);
    values(i, 0) = series(coeffs, K, s(i), 0);
  }
  const Eigen::MatrixXd fit = fit_fourier(s, values, K);
  EXPECT_LT((fit.col(0) - coeffs).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Fourier, OrdersMatchExplicitFormulas) {
  FourierBasis basis(3);
  const double s = 0.3;
  Eigen::VectorXd phi(6);
  basis.eval(s, 1, phi.data());
  // d/ds cos(2 pi 2 s) = -4 pi sin(4 pi s)
  EXPECT_NEAR(phi(1), -2 * kTwoPi * std::sin(2 * kTwoPi * s), 1e-12);
  basis.eval(s, -1, phi.data());
  // antiderivative of sin(2 pi 3 s) = -cos(6 pi s) / (6 pi)
  EXPECT_NEAR(phi(5), -std::cos(3 * kTwoPi * s) / (3 * kTwoPi), 1e-12);
}

/// Derivatives and integral agree with central differences at s = 0, just below 1, and random s.
TEST(Fourier, DerivativesAndIntegralMatchCentralDifferences) {
  const int K = 8;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n01;
  Eigen::VectorXd c(2 * K);
  for (int i = 0; i < 2 * K; ++i) c(i) = n01(rng) / (1 + i % K);
  std::vector<double> points = {0.0, 1.0 - 1e-9, 0.5, 1.0, 2.25, -0.3};
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 20; ++i) points.push_back(u(rng));
  const double h = 1e-5;
  // A bound on |f^(p)| from the coefficients: sum |c_k| (2 pi k)^p (index i is harmonic i % K + 1).
  auto bound = [&](int p) {
    double b = 0.0;
    for (int i = 0; i < 2 * K; ++i) b += std::abs(c(i)) * std::pow(kTwoPi * (i % K + 1), p);
    return b;
  };
  for (int order = -1; order <= 2; ++order) {
    // The central difference's own error: h^2/6 |f^(order+3)| (truncation) plus the rounding of
    // two values of f^(order) divided by 2h; a factor 4 of headroom. For the third derivative
    // this is ~1e-7 relative; a wrong derivative (sign, factor, phase) is off by O(1).
    const double tol = 4.0 * (h * h / 6.0 * bound(order + 3) + 4e-16 * bound(order) / h);
    ASSERT_LT(tol, 1e-5 * bound(order + 1)) << "the check must be tight, order " << order;
    for (double s : points) {
      const double numeric = (series(c, K, s + h, order) - series(c, K, s - h, order)) / (2 * h);
      const double analytic = series(c, K, s, order + 1);
      EXPECT_NEAR(numeric, analytic, tol) << "s=" << s << " order=" << order;
    }
  }
}

TEST(Fourier, IsPeriodic) {
  FourierBasis basis(6);
  Eigen::MatrixXd a(5, 12), b(5, 12);
  basis.eval_orders(0.37, -1, 3, a);
  basis.eval_orders(3.37, -1, 3, b);
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(Fourier, RejectsBadArguments) {
  EXPECT_THROW(FourierBasis(0), std::invalid_argument);
  EXPECT_THROW(FourierBasis(kMaxHarmonics + 1), std::invalid_argument);
  EXPECT_THROW(fit_fourier(Eigen::VectorXd::Zero(5), Eigen::MatrixXd::Zero(5, 1), 3), std::invalid_argument);
  EXPECT_THROW(fit_fourier(Eigen::VectorXd::Zero(5), Eigen::MatrixXd::Zero(6, 1), 1), std::invalid_argument);
}

}  // namespace
}  // namespace gaitcast

namespace gaitcast {
namespace {
TEST(Fourier, Eval01MatchesEval) {
  FourierBasis basis(9);
  Eigen::VectorXd a(18), b(18), c(18), d(18);
  for (double s : {0.0, 0.123, 0.999999, 3.7}) {
    basis.eval01(s, a.data(), b.data());
    basis.eval(s, 0, c.data());
    basis.eval(s, 1, d.data());
    EXPECT_LT((a - c).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((b - d).cwiseAbs().maxCoeff(), 1e-9);
  }
}
}  // namespace
}  // namespace gaitcast

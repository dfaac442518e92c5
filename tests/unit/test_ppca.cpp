#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "learning/ppca.hpp"

namespace gaitcast {
namespace {

/// Samples from a known PPCA model y = W x + mu + eps.
struct KnownModel {
  Eigen::MatrixXd W;
  Eigen::VectorXd mu;
  double sigma2;
};

KnownModel make_model(int D, int m, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01;
  KnownModel k;
  // Orthogonal directions with well-separated scales.
  Eigen::MatrixXd A(D, m);
  for (int i = 0; i < D; ++i)
    for (int j = 0; j < m; ++j) A(i, j) = n01(rng);
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(A);
  const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(D, m);
  k.W = Q;
  for (int j = 0; j < m; ++j) k.W.col(j) *= 3.0 * (m - j);
  k.mu = Eigen::VectorXd::LinSpaced(D, -1.0, 2.0);
  k.sigma2 = 0.04;
  return k;
}

Eigen::MatrixXd sample(const KnownModel& k, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01;
  const auto D = k.W.rows(), m = k.W.cols();
  Eigen::MatrixXd Y(n, D);
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd x(m), e(D);
    for (int j = 0; j < m; ++j) x(j) = n01(rng);
    for (int j = 0; j < D; ++j) e(j) = std::sqrt(k.sigma2) * n01(rng);
    Y.row(i) = (k.W * x + k.mu + e).transpose();
  }
  return Y;
}

/// Compares model covariances H H^T + s2 I, which are rotation invariant.
double covariance_rel_error(const Eigen::MatrixXd& H1, double s1, const Eigen::MatrixXd& H2, double s2) {
  const auto D = H1.rows();
  const Eigen::MatrixXd C1 = H1 * H1.transpose() + s1 * Eigen::MatrixXd::Identity(D, D);
  const Eigen::MatrixXd C2 = H2 * H2.transpose() + s2 * Eigen::MatrixXd::Identity(D, D);
  return (C1 - C2).norm() / C2.norm();
}

TEST(Ppca, ClosedFormRecoversKnownLowRankCovariance) {
  const KnownModel k = make_model(40, 3, 1);
  const Eigen::MatrixXd Y = sample(k, 20000, 2);
  const PpcaResult r = ppca_closed_form(Y, 3);
  EXPECT_LT(covariance_rel_error(r.H, r.sigma2, k.W, k.sigma2), 0.03);
  EXPECT_NEAR(r.sigma2, k.sigma2, 0.003);
  EXPECT_LT((r.mean - k.mu).cwiseAbs().maxCoeff(), 0.2);
  // Modes orthogonal and sorted by decreasing variance.
  const Eigen::MatrixXd G = r.H.transpose() * r.H;
  EXPECT_LT((G - Eigen::MatrixXd(G.diagonal().asDiagonal())).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_GT(G(0, 0), G(1, 1));
  EXPECT_GT(G(1, 1), G(2, 2));
  EXPECT_GT(r.explained_variance(0), r.explained_variance(1));
  EXPECT_LT(r.explained_variance.sum(), 1.0);
}

TEST(Ppca, ClosedFormExactOnEigenDecomposition) {
  // H must equal U_m (Lambda_m - sigma2)^1/2 of the sample covariance.
  const KnownModel k = make_model(12, 2, 3);
  const Eigen::MatrixXd Y = sample(k, 500, 4);
  const PpcaResult r = ppca_closed_form(Y, 2);
  const Eigen::MatrixXd c = Y.rowwise() - Y.colwise().mean();
  const Eigen::MatrixXd S = c.transpose() * c / 500.0;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(S);
  const Eigen::VectorXd lam = eig.eigenvalues().reverse();
  EXPECT_NEAR(r.sigma2, lam.tail(10).mean(), 1e-12);
  EXPECT_NEAR(r.H.col(0).squaredNorm(), lam(0) - r.sigma2, 1e-9);
}

TEST(Ppca, EmWithMissingEntriesRecoversTheModel) {
  const KnownModel k = make_model(30, 3, 5);
  Eigen::MatrixXd Y = sample(k, 4000, 6);
  std::mt19937_64 rng(9);
  std::bernoulli_distribution drop(0.3);
  // Drop the last two columns in 30 % of rows, like strides without FF/HO.
  for (int i = 0; i < Y.rows(); ++i)
    if (drop(rng)) Y(i, 28) = Y(i, 29) = std::numeric_limits<double>::quiet_NaN();
  const PpcaResult r = ppca_em(Y, 3);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(covariance_rel_error(r.H, r.sigma2, k.W, k.sigma2), 0.06);
  EXPECT_NEAR(r.sigma2, k.sigma2, 0.006);
  EXPECT_EQ(r.scores.rows(), Y.rows());
}

TEST(Ppca, EmOnCompleteDataEqualsClosedForm) {
  const KnownModel k = make_model(10, 2, 7);
  const Eigen::MatrixXd Y = sample(k, 300, 8);
  const PpcaResult a = ppca_em(Y, 2);
  const PpcaResult b = ppca_closed_form(Y, 2);
  EXPECT_LT((a.H - b.H).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Ppca, RejectsBadInput) {
  Eigen::MatrixXd Y = Eigen::MatrixXd::Random(10, 5);
  EXPECT_THROW(ppca_closed_form(Y, 5), std::invalid_argument);
  EXPECT_THROW(ppca_closed_form(Y.topRows(1), 1), std::invalid_argument);
  Y(3, 2) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(ppca_em(Y, 1), std::invalid_argument);
  Y(3, 2) = 0;
  Y.col(4).setConstant(std::numeric_limits<double>::quiet_NaN());
  EXPECT_THROW(ppca_em(Y, 1), std::invalid_argument);
}

TEST(Ppca, ZeroModesIsMeanAndTotalVariance) {
  const KnownModel k = make_model(8, 2, 11);
  const Eigen::MatrixXd Y = sample(k, 200, 12);
  const PpcaResult r = ppca_closed_form(Y, 0);
  const Eigen::MatrixXd c = Y.rowwise() - Y.colwise().mean();
  EXPECT_NEAR(r.sigma2, (c.transpose() * c / 200.0).trace() / 8.0, 1e-12);
  EXPECT_EQ(r.H.cols(), 0);
}

}  // namespace
}  // namespace gaitcast

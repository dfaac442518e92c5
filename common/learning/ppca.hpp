#pragma once
/// @file ppca.hpp
/// @brief Probabilistic PCA (Tipping & Bishop 1999), the paper's eq. (6): y = H x* + b + eps,
/// x* ~ N(0, I_m), eps ~ N(0, sigma^2 I).
///
/// Two solvers with the same result type:
/// - ppca_closed_form(): maximum likelihood from the sample covariance's eigen-decomposition,
///   H = U_m (Lambda_m - sigma^2 I)^{1/2}, sigma^2 = mean of the discarded eigenvalues.
/// - ppca_em(): EM with missing entries (NaN), the algorithm MATLAB's `ppca` implements (the
///   paper's ref. [37]). Used when some strides lack FF/HO: each E-step uses only the observed
///   entries of a sample, so a stride without FF still informs the trajectory modes and TO.
/// Both return H in the rotation-free principal-axes form (columns orthogonal, sorted by
/// decreasing variance, sign fixed so each column's largest-magnitude entry is positive).

#include <Eigen/Core>

namespace gaitcast {

struct PpcaResult {
  Eigen::MatrixXd H;     ///< D x m modes
  Eigen::VectorXd mean;  ///< D
  double sigma2 = 0.0;   ///< residual variance per dimension
  /// Fraction of the total variance explained by each mode (m entries; the rest is residual).
  Eigen::VectorXd explained_variance;
  Eigen::MatrixXd scores;  ///< n x m posterior means E[x* | y_n] of the training samples
  int iterations = 0;      ///< EM iterations (0 for the closed form)
  bool converged = true;
  double log_likelihood = 0.0;  ///< per sample, observed entries only
};

struct PpcaEmOptions {
  int max_iterations = 1000;
  double tolerance = 1e-8;  ///< relative change of the per-sample log-likelihood
  double min_sigma2 = 1e-12;
};

/// Closed-form ML PPCA of complete data Y (n x D, no NaN). Throws std::invalid_argument when
/// m >= D, n < 2, or Y has non-finite entries.
PpcaResult ppca_closed_form(const Eigen::MatrixXd& Y, int modes);

/// EM PPCA allowing NaN entries as "missing". Every column must be observed at least twice.
PpcaResult ppca_em(const Eigen::MatrixXd& Y, int modes, const PpcaEmOptions& options = {});

}  // namespace gaitcast

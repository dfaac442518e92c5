#include "gait/ppca.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <map>
#include <vector>
#include <stdexcept>
#include <string>

namespace gaitcast {
namespace {

void check_shape(const Eigen::MatrixXd& Y, int modes) {
  if (Y.rows() < 2) throw std::invalid_argument("PPCA needs at least 2 samples, got " + std::to_string(Y.rows()));
  if (modes < 0 || modes >= Y.cols()) {
    throw std::invalid_argument("PPCA modes must be in [0, " + std::to_string(Y.cols() - 1) + "], got " +
                                std::to_string(modes));
  }
}

/// Sign convention that makes results reproducible: largest-magnitude entry of each column > 0.
void fix_signs(Eigen::MatrixXd& H) {
  for (Eigen::Index j = 0; j < H.cols(); ++j) {
    Eigen::Index imax = 0;
    H.col(j).cwiseAbs().maxCoeff(&imax);
    if (H(imax, j) < 0) H.col(j) *= -1.0;
  }
}

/// Posterior means of x* for complete rows: E[x|y] = M^-1 H^T (y - b), M = H^T H + sigma^2 I.
Eigen::MatrixXd complete_scores(const Eigen::MatrixXd& Y, const Eigen::MatrixXd& H, const Eigen::VectorXd& b,
                                double sigma2) {
  const Eigen::Index m = H.cols();
  if (m == 0) return Eigen::MatrixXd(Y.rows(), 0);
  const Eigen::MatrixXd M = H.transpose() * H + sigma2 * Eigen::MatrixXd::Identity(m, m);
  const Eigen::MatrixXd centered = Y.rowwise() - b.transpose();
  return M.ldlt().solve(H.transpose() * centered.transpose()).transpose();
}

}  // namespace

PpcaResult ppca_closed_form(const Eigen::MatrixXd& Y, int modes) {
  check_shape(Y, modes);
  if (!Y.allFinite()) throw std::invalid_argument("ppca_closed_form: data has NaN/Inf entries (use ppca_em)");
  const Eigen::Index n = Y.rows(), D = Y.cols();
  PpcaResult r;
  r.mean = Y.colwise().mean().transpose();
  const Eigen::MatrixXd centered = Y.rowwise() - r.mean.transpose();
  const Eigen::MatrixXd S = centered.transpose() * centered / static_cast<double>(n);  // ML covariance
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(S);
  // Eigen sorts ascending; reverse to descending.
  const Eigen::VectorXd lambda = eig.eigenvalues().reverse().cwiseMax(0.0);
  const Eigen::MatrixXd U = eig.eigenvectors().rowwise().reverse();
  const double total = lambda.sum();
  r.sigma2 = std::max(lambda.tail(D - modes).sum() / static_cast<double>(D - modes), 1e-12);
  r.H.resize(D, modes);
  r.explained_variance.resize(modes);
  for (int j = 0; j < modes; ++j) {
    r.H.col(j) = U.col(j) * std::sqrt(std::max(lambda(j) - r.sigma2, 0.0));
    r.explained_variance(j) = total > 0 ? lambda(j) / total : 0.0;
  }
  fix_signs(r.H);
  r.scores = complete_scores(Y, r.H, r.mean, r.sigma2);
  // Log-likelihood per sample: -0.5 (D log 2pi + log|C| + tr(C^-1 S)), C = H H^T + sigma^2 I.
  double logdet = 0.0, trace_term = 0.0;
  for (Eigen::Index i = 0; i < D; ++i) {
    const double c = i < modes ? std::max(lambda(i), r.sigma2) : r.sigma2;
    logdet += std::log(c);
    trace_term += lambda(i) / c;
  }
  r.log_likelihood = -0.5 * (static_cast<double>(D) * std::log(2.0 * M_PI) + logdet + trace_term);
  return r;
}

PpcaResult ppca_em(const Eigen::MatrixXd& Y, int modes, const PpcaEmOptions& options) {
  check_shape(Y, modes);
  const Eigen::Index n = Y.rows(), D = Y.cols(), m = modes;
  // Observed mask; every column needs observations to have a mean at all.
  Eigen::Array<bool, Eigen::Dynamic, Eigen::Dynamic> obs(n, D);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index d = 0; d < D; ++d) {
      const double y = Y(i, d);
      if (std::isinf(y)) throw std::invalid_argument("ppca_em: infinite entry at row " + std::to_string(i));
      obs(i, d) = !std::isnan(y);
    }
  for (Eigen::Index d = 0; d < D; ++d) {
    if (obs.col(d).count() < 2) {
      throw std::invalid_argument("ppca_em: column " + std::to_string(d) + " is observed in fewer than 2 samples");
    }
  }
  if (obs.all()) return ppca_closed_form(Y, modes);  // exact, and what EM converges to

  // Samples share few missing-data patterns (complete, no FF, no FF/HO, ...): group them so
  // the E-step costs one m x m factorization per pattern, not per sample.
  struct Pattern {
    std::vector<Eigen::Index> rows, observed;
    Eigen::MatrixXd Minv, S;  // M^-1 and sum over its rows of E[x x^T]
  };
  std::vector<Pattern> patterns;
  {
    std::map<std::vector<bool>, std::size_t> index;
    for (Eigen::Index i = 0; i < n; ++i) {
      std::vector<bool> key(static_cast<std::size_t>(D));
      for (Eigen::Index d = 0; d < D; ++d) key[static_cast<std::size_t>(d)] = obs(i, d);
      auto it = index.find(key);
      if (it == index.end()) {
        it = index.emplace(key, patterns.size()).first;
        Pattern p;
        for (Eigen::Index d = 0; d < D; ++d)
          if (obs(i, d)) p.observed.push_back(d);
        patterns.push_back(std::move(p));
      }
      patterns[it->second].rows.push_back(i);
    }
  }

  // Initialize from the closed form on mean-imputed data.
  Eigen::VectorXd mu(D);
  for (Eigen::Index d = 0; d < D; ++d) {
    double s = 0;
    for (Eigen::Index i = 0; i < n; ++i)
      if (obs(i, d)) s += Y(i, d);
    mu(d) = s / static_cast<double>(obs.col(d).count());
  }
  Eigen::MatrixXd Yz = Y;  // missing entries set to 0 so they drop out of sums below
  Eigen::MatrixXd Yimp = Y;
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index d = 0; d < D; ++d)
      if (!obs(i, d)) {
        Yimp(i, d) = mu(d);
        Yz(i, d) = 0.0;
      }
  const Eigen::MatrixXd obs_d = obs.cast<double>();
  const PpcaResult init = ppca_closed_form(Yimp, modes);
  Eigen::MatrixXd W = init.H;
  double sigma2 = init.sigma2;

  Eigen::MatrixXd Ex(n, m);
  double prev_ll = -std::numeric_limits<double>::infinity();
  PpcaResult r;
  r.converged = false;
  const double log2pi = std::log(2.0 * M_PI);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(m, m);
  for (int it = 1; it <= options.max_iterations; ++it) {
    // E-step on the observed entries of each sample; accumulate the observed log-likelihood
    // with the matrix determinant lemma and Woodbury identity.
    double ll = 0.0;
    for (Pattern& p : patterns) {
      const auto no = static_cast<Eigen::Index>(p.observed.size());
      Eigen::MatrixXd Wo(no, m);
      for (Eigen::Index k = 0; k < no; ++k) Wo.row(k) = W.row(p.observed[static_cast<std::size_t>(k)]);
      const Eigen::LDLT<Eigen::MatrixXd> Mf(Wo.transpose() * Wo + sigma2 * I);
      p.Minv = Mf.solve(I);
      const double logdetC = static_cast<double>(no - m) * std::log(sigma2) + Mf.vectorD().array().log().sum();
      Eigen::MatrixXd E(static_cast<Eigen::Index>(p.rows.size()), no);  // centered observed data
      for (std::size_t r_i = 0; r_i < p.rows.size(); ++r_i)
        for (Eigen::Index k = 0; k < no; ++k) {
          const Eigen::Index d = p.observed[static_cast<std::size_t>(k)];
          E(static_cast<Eigen::Index>(r_i), k) = Y(p.rows[r_i], d) - mu(d);
        }
      const Eigen::MatrixXd WtY = E * Wo;  // rows: (W_o^T e)^T
      const Eigen::MatrixXd X = WtY * p.Minv;
      for (std::size_t r_i = 0; r_i < p.rows.size(); ++r_i) Ex.row(p.rows[r_i]) = X.row(static_cast<Eigen::Index>(r_i));
      p.S = static_cast<double>(p.rows.size()) * sigma2 * p.Minv + X.transpose() * X;
      const double quad = (E.squaredNorm() - (WtY.array() * X.array()).sum()) / sigma2;
      ll += -0.5 * (static_cast<double>(p.rows.size()) * (static_cast<double>(no) * log2pi + logdetC) + quad);
    }
    ll /= static_cast<double>(n);
    // M-step: means, then modes per dimension from the patterns observing it, then sigma^2.
    const Eigen::MatrixXd WEx = Ex * W.transpose();  // n x D
    for (Eigen::Index d = 0; d < D; ++d) {
      mu(d) = (obs_d.col(d).array() * (Yz.col(d) - WEx.col(d)).array()).sum() / obs_d.col(d).sum();
    }
    const Eigen::MatrixXd Ec = (Yz.rowwise() - mu.transpose()).cwiseProduct(obs_d);  // 0 where missing
    const Eigen::MatrixXd B = Ec.transpose() * Ex;                                       // D x m
    double sse = 0.0;
    for (Eigen::Index d = 0; d < D; ++d) {
      Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m, m);
      for (const Pattern& p : patterns)
        if (obs(p.rows.front(), d)) A += p.S;
      if (m > 0) W.row(d) = A.ldlt().solve(B.row(d).transpose()).transpose();
      const Eigen::RowVectorXd w = W.row(d);
      sse += Ec.col(d).squaredNorm() - 2.0 * w.dot(B.row(d)) + (w * A * w.transpose())(0, 0);
    }
    sigma2 = std::max(sse / obs_d.sum(), options.min_sigma2);
    r.iterations = it;
    r.log_likelihood = ll;
    if (std::abs(ll - prev_ll) <= options.tolerance * std::max(1.0, std::abs(ll))) {
      r.converged = true;
      break;
    }
    prev_ll = ll;
  }

  // Rotate to principal axes: W = U S V^T -> U S; scores rotate by V.
  r.mean = mu;
  r.sigma2 = sigma2;
  if (m > 0) {
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(W, Eigen::ComputeThinU | Eigen::ComputeThinV);
    r.H = svd.matrixU() * svd.singularValues().asDiagonal();
    Eigen::MatrixXd V = svd.matrixV();
    // Keep the sign fix consistent between H and the scores.
    for (Eigen::Index j = 0; j < m; ++j) {
      Eigen::Index imax = 0;
      r.H.col(j).cwiseAbs().maxCoeff(&imax);
      if (r.H(imax, j) < 0) {
        r.H.col(j) *= -1.0;
        V.col(j) *= -1.0;
      }
    }
    r.scores = Ex * V;
    const double total = r.H.squaredNorm() + static_cast<double>(D) * sigma2;
    r.explained_variance = (svd.singularValues().array().square() + sigma2) / total;
  } else {
    r.H.resize(D, 0);
    r.scores.resize(n, 0);
    r.explained_variance.resize(0);
  }
  return r;
}

}  // namespace gaitcast

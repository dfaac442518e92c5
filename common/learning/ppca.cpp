#include "learning/ppca.hpp"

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

/// Closed-form ML PPCA of a covariance S (Tipping & Bishop 1999, eq. 7–8 there): H, sigma^2 and
/// the explained variance into r; returns the eigenvalues, descending. Also the M-step of the
/// missing-data EM.
Eigen::VectorXd ppca_from_covariance(const Eigen::MatrixXd& S, int modes, PpcaResult& r) {
  const Eigen::Index D = S.rows();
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
  return lambda;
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
  const Eigen::VectorXd lambda = ppca_from_covariance(S, modes, r);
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
  const Eigen::Index n = Y.rows(), D = Y.cols();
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

  // EM for a Gaussian with the PPCA covariance C = H H^T + s2 I and missing entries, on the
  // complete-data sufficient statistics: the E-step fills each missing block with its
  // conditional mean given the observed entries and adds its conditional covariance to S; the
  // M-step is the closed-form PPCA of that S. The latent x* is integrated out analytically, so
  // this converges in tens of iterations where the latent-variable EM (Tipping & Bishop §3.2)
  // crawls when sigma^2 is small (measured: thousands of iterations, not converged).
  // Samples share few missing patterns (no FF, no FF/HO, ...): group them.
  struct Pattern {
    std::vector<Eigen::Index> rows, observed, missing;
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
        for (Eigen::Index d = 0; d < D; ++d) (obs(i, d) ? p.observed : p.missing).push_back(d);
        patterns.push_back(std::move(p));
      }
      patterns[it->second].rows.push_back(i);
    }
  }

  // Start: closed form on mean-imputed data.
  Eigen::MatrixXd Yc = Y;
  for (Eigen::Index d = 0; d < D; ++d) {
    double s = 0;
    for (Eigen::Index i = 0; i < n; ++i)
      if (obs(i, d)) s += Y(i, d);
    const double mean = s / static_cast<double>(obs.col(d).count());
    for (Eigen::Index i = 0; i < n; ++i)
      if (!obs(i, d)) Yc(i, d) = mean;
  }
  PpcaResult r = ppca_closed_form(Yc, modes);
  r.converged = false;
  const double log2pi = std::log(2.0 * M_PI);
  double prev_ll = -std::numeric_limits<double>::infinity();
  for (int it = 1; it <= options.max_iterations; ++it) {
    const Eigen::MatrixXd C =
        r.H * r.H.transpose() + std::max(r.sigma2, options.min_sigma2) * Eigen::MatrixXd::Identity(D, D);
    Eigen::MatrixXd S_extra = Eigen::MatrixXd::Zero(D, D);
    double ll = 0.0;
    for (const Pattern& p : patterns) {
      const auto no = static_cast<Eigen::Index>(p.observed.size());
      const auto nm = static_cast<Eigen::Index>(p.missing.size());
      Eigen::MatrixXd Coo(no, no), Cmo(nm, no), Cmm(nm, nm);
      for (Eigen::Index a = 0; a < no; ++a)
        for (Eigen::Index b = 0; b < no; ++b) Coo(a, b) = C(p.observed[a], p.observed[b]);
      for (Eigen::Index a = 0; a < nm; ++a) {
        for (Eigen::Index b = 0; b < no; ++b) Cmo(a, b) = C(p.missing[a], p.observed[b]);
        for (Eigen::Index b = 0; b < nm; ++b) Cmm(a, b) = C(p.missing[a], p.missing[b]);
      }
      const Eigen::LLT<Eigen::MatrixXd> Coo_f(Coo);
      const double logdet = 2.0 * Coo_f.matrixL().toDenseMatrix().diagonal().array().log().sum();
      Eigen::MatrixXd E(static_cast<Eigen::Index>(p.rows.size()), no);  // centered observed data
      for (std::size_t k = 0; k < p.rows.size(); ++k)
        for (Eigen::Index a = 0; a < no; ++a) E(static_cast<Eigen::Index>(k), a) = Y(p.rows[k], p.observed[a]) - r.mean(p.observed[a]);
      const Eigen::MatrixXd CinvE = Coo_f.solve(E.transpose());  // no x rows
      ll += -0.5 * (static_cast<double>(p.rows.size()) * (static_cast<double>(no) * log2pi + logdet) +
                    (E.transpose().array() * CinvE.array()).sum());
      if (nm == 0) continue;
      // Conditional mean and covariance of the missing block (Gaussian conditioning).
      const Eigen::MatrixXd fill = Cmo * CinvE;  // nm x rows
      for (std::size_t k = 0; k < p.rows.size(); ++k)
        for (Eigen::Index a = 0; a < nm; ++a) Yc(p.rows[k], p.missing[a]) = r.mean(p.missing[a]) + fill(a, static_cast<Eigen::Index>(k));
      const Eigen::MatrixXd cond = Cmm - Cmo * Coo_f.solve(Cmo.transpose());
      for (Eigen::Index a = 0; a < nm; ++a)
        for (Eigen::Index b = 0; b < nm; ++b)
          S_extra(p.missing[a], p.missing[b]) += static_cast<double>(p.rows.size()) * cond(a, b);
    }
    ll /= static_cast<double>(n);
    // M-step on the expected sufficient statistics.
    r.mean = Yc.colwise().mean().transpose();
    const Eigen::MatrixXd centered = Yc.rowwise() - r.mean.transpose();
    const Eigen::MatrixXd S = (centered.transpose() * centered + S_extra) / static_cast<double>(n);
    ppca_from_covariance(S, modes, r);
    r.iterations = it;
    r.log_likelihood = ll;
    if (std::abs(ll - prev_ll) <= options.tolerance * std::max(1.0, std::abs(ll))) {
      r.converged = true;
      break;
    }
    prev_ll = ll;
  }

  // Posterior means of x* from the observed entries only: E[x|y_O] = M^-1 H_O^T (y_O - mu_O).
  r.scores.resize(n, modes);
  if (modes > 0) {
    for (const Pattern& p : patterns) {
      const auto no = static_cast<Eigen::Index>(p.observed.size());
      Eigen::MatrixXd Ho(no, modes);
      for (Eigen::Index a = 0; a < no; ++a) Ho.row(a) = r.H.row(p.observed[a]);
      const Eigen::MatrixXd M = Ho.transpose() * Ho + r.sigma2 * Eigen::MatrixXd::Identity(modes, modes);
      const Eigen::LDLT<Eigen::MatrixXd> Mf(M);
      for (Eigen::Index row : p.rows) {
        Eigen::VectorXd e(no);
        for (Eigen::Index a = 0; a < no; ++a) e(a) = Y(row, p.observed[a]) - r.mean(p.observed[a]);
        r.scores.row(row) = Mf.solve(Ho.transpose() * e).transpose();
      }
    }
  }
  return r;
}

}  // namespace gaitcast

#include "model/fourier.hpp"

#include <Eigen/QR>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gaitcast {
namespace {
constexpr double kTwoPi = 6.28318530717958647692;

/// cos(k theta), sin(k theta) for k = 1..K by the angle-addition recurrence.
void harmonics_at(double s, int K, double* c, double* sn) {
  const double frac = s - std::floor(s);  // periodic; keeps the argument small for accuracy
  const double theta = kTwoPi * frac;
  const double c1 = std::cos(theta), s1 = std::sin(theta);
  c[0] = c1;
  sn[0] = s1;
  for (int k = 1; k < K; ++k) {
    c[k] = c[k - 1] * c1 - sn[k - 1] * s1;
    sn[k] = sn[k - 1] * c1 + c[k - 1] * s1;
  }
}

/// d^p/ds^p of cos(w s) = w^p cos(w s + p pi/2), of sin(w s) = w^p sin(w s + p pi/2), w = 2 pi k.
/// p = -1 gives the antiderivative (w^-1 sin, -w^-1 cos). Writes cos rows to out[0..K), sin rows
/// to out[K..2K).
void apply_order(const double* c, const double* sn, int K, int p, double* out) {
  const int quarter = ((p % 4) + 4) % 4;
  for (int k = 0; k < K; ++k) {
    const double w = kTwoPi * (k + 1);
    double scale = 1.0;
    if (p > 0) {
      for (int i = 0; i < p; ++i) scale *= w;
    } else if (p < 0) {
      scale = 1.0 / w;
    }
    double dc = 0.0, ds = 0.0;  // rotated (cos, sin) by quarter * pi/2
    switch (quarter) {
      case 0: dc = c[k]; ds = sn[k]; break;
      case 1: dc = -sn[k]; ds = c[k]; break;
      case 2: dc = -c[k]; ds = -sn[k]; break;
      default: dc = sn[k]; ds = -c[k]; break;
    }
    out[k] = scale * dc;
    out[K + k] = scale * ds;
  }
}
}  // namespace

FourierBasis::FourierBasis(int harmonics) : harmonics_(harmonics) {
  if (harmonics < 1 || harmonics > kMaxHarmonics) {
    throw std::invalid_argument("FourierBasis: harmonics must be in [1, " + std::to_string(kMaxHarmonics) +
                                "], got " + std::to_string(harmonics));
  }
}

void FourierBasis::eval(double s, int order, double* out) const {
  std::array<double, kMaxHarmonics> c{}, sn{};
  harmonics_at(s, harmonics_, c.data(), sn.data());
  apply_order(c.data(), sn.data(), harmonics_, order, out);
}

void FourierBasis::eval01(double s, double* phi, double* dphi) const {
  const int K = harmonics_;
  harmonics_at(s, K, phi, phi + K);  // cos into phi[0..K), sin into phi[K..2K)
  for (int k = 0; k < K; ++k) {
    const double w = kTwoPi * (k + 1);
    dphi[k] = -w * phi[K + k];  // d/ds cos = -w sin
    dphi[K + k] = w * phi[k];   // d/ds sin =  w cos
  }
}

void FourierBasis::eval_orders(double s, int min_order, int max_order, Eigen::Ref<Eigen::MatrixXd> out) const {
  std::array<double, kMaxHarmonics> c{}, sn{};
  std::array<double, 2 * kMaxHarmonics> row{};
  harmonics_at(s, harmonics_, c.data(), sn.data());
  for (int p = min_order; p <= max_order; ++p) {
    apply_order(c.data(), sn.data(), harmonics_, p, row.data());
    for (int i = 0; i < size(); ++i) out(p - min_order, i) = row[static_cast<std::size_t>(i)];
  }
}

Eigen::MatrixXd fit_fourier(const Eigen::VectorXd& s, const Eigen::MatrixXd& values, int harmonics) {
  const FourierBasis basis(harmonics);
  if (s.size() != values.rows()) {
    throw std::invalid_argument("fit_fourier: " + std::to_string(s.size()) + " phases but " +
                                std::to_string(values.rows()) + " value rows");
  }
  if (s.size() < basis.size()) {
    throw std::invalid_argument("fit_fourier: " + std::to_string(s.size()) + " samples cannot determine " +
                                std::to_string(basis.size()) + " coefficients");
  }
  Eigen::MatrixXd A(s.size(), basis.size());
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    Eigen::RowVectorXd row(basis.size());
    basis.eval(s(i), 0, row.data());
    A.row(i) = row;
  }
  // Column-pivoting QR: robust when d points on a closed interval repeat s=0 and s=1.
  return A.colPivHouseholderQr().solve(values);
}

}  // namespace gaitcast

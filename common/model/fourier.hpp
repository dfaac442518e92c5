#pragma once
/// @file fourier.hpp
/// @brief Period-1 Fourier basis without offset term (paper eq. 11) and its least-squares fit.
///
/// phi(s) = [cos(2 pi k s)]_{k=1..K} ++ [sin(2 pi k s)]_{k=1..K}. There is no constant term
/// because the mean joint velocity over a stride is zero (§IV-A); hence the antiderivative is
/// again such a series and the joint angle (eq. 31–34) has a closed form.

#include <Eigen/Core>

namespace gaitcast {

/// Largest number of harmonics supported; lets the hot path keep its trig buffers on the stack.
constexpr int kMaxHarmonics = 32;

class FourierBasis {
 public:
  explicit FourierBasis(int harmonics = 1);
  int harmonics() const { return harmonics_; }
  int size() const { return 2 * harmonics_; }

  /// d^order/ds^order phi(s) for order in [-1, 3]; order -1 is the antiderivative with zero
  /// constant. `out` must hold size() doubles. Uses the Chebyshev-style recurrence
  /// cos((k+1)t), sin((k+1)t) from cos(kt), sin(kt): two trig calls per evaluation, no allocation.
  /// Periodic: s is reduced modulo 1 first, so s >= 1 and s < 0 are valid.
  void eval(double s, int order, double* out) const;

  /// Value and first derivative together (the estimator's hot path): one trig evaluation.
  void eval01(double s, double* phi, double* dphi) const;

  /// Orders min_order..max_order at once from one trig evaluation: row r of `out`
  /// ((max-min+1) x size()) is order min_order + r.
  void eval_orders(double s, int min_order, int max_order, Eigen::Ref<Eigen::MatrixXd> out) const;

 private:
  int harmonics_;
};

/// Least-squares Fourier coefficients (2K x cols) of `values` (n x cols) sampled at phases `s`.
/// Throws std::invalid_argument on size mismatch, K < 1, K > kMaxHarmonics or n < 2K.
Eigen::MatrixXd fit_fourier(const Eigen::VectorXd& s, const Eigen::MatrixXd& values, int harmonics);

}  // namespace gaitcast

/// @file synth_curves.cpp
/// @brief Population mean gait curves, shape modes and the event-preserving warp (see
/// synth_curves.hpp for the model).

#include "data/synth_curves.hpp"

#include <Eigen/Dense>

namespace gaitcast::synth_detail {
namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;
constexpr int kHarmonics = 8;  ///< harmonics of the mean curves

/// (stride fraction, degrees). constexpr so they are constant-initialized: the mean curves
/// may be needed during another translation unit's static initialization.
struct KeyPoint {
  double s;
  double deg;
};

/// Hand-specified key points (stride fraction, degrees) of normal adult sagittal gait at
/// preferred speed, read off textbook curves (Perry & Burnfield; Winter 2009) and checked
/// against the shape of ../shared/data/cmu-walk. IC at s = 0, FF ≈ 0.13, HO ≈ 0.42, TO ≈ 0.62.
/// Hip: ~26° flexed at IC, extends to ~−12° at s ≈ 0.53, peak flexion ~28° in late swing.
constexpr KeyPoint kHipKeys[] = {
    {0.00, 26.0}, {0.05, 25.0}, {0.10, 22.0}, {0.20, 13.0}, {0.30, 4.0},
    {0.40, -4.0}, {0.48, -10.0}, {0.53, -12.0}, {0.58, -9.0}, {0.62, -4.0},
    {0.70, 8.0},  {0.78, 20.0}, {0.85, 27.0}, {0.88, 28.0}, {0.94, 27.5}};
/// Knee: loading-response flexion ~18° at 0.15, near extension ~5° at 0.41, swing peak ~61°
/// at 0.73, almost straight before IC.
constexpr KeyPoint kKneeKeys[] = {
    {0.00, 5.0},  {0.04, 10.0}, {0.10, 16.5}, {0.15, 18.0}, {0.20, 16.0}, {0.28, 10.0},
    {0.36, 6.0},  {0.41, 5.0},  {0.47, 8.0},  {0.53, 16.0}, {0.58, 28.0}, {0.62, 39.0},
    {0.67, 53.0}, {0.72, 61.0}, {0.76, 60.0}, {0.82, 48.0}, {0.88, 28.0}, {0.93, 10.0},
    {0.97, 3.0}};
/// Ankle: ~−5° plantarflexion after IC (heel rocker), dorsiflexion ~12° at 0.45, push-off to
/// ~−17° just after TO, back to neutral in swing.
constexpr KeyPoint kAnkleKeys[] = {
    {0.00, 0.0},   {0.03, -3.5},  {0.07, -5.0}, {0.12, -2.0}, {0.20, 4.0},  {0.30, 8.5},
    {0.45, 12.0},  {0.50, 10.5},  {0.55, 4.0},  {0.59, -7.0}, {0.625, -17.5}, {0.65, -17.0},
    {0.70, -9.0},  {0.76, -3.0},  {0.88, 0.5}};

/// Coefficients [a0, a1, b1, ..., aK, bK] of θ(c) = a0 + Σ a_k cos 2πkc + b_k sin 2πkc.
using Coeffs = std::array<double, 2 * kHarmonics + 1>;

/// Least squares through the key points with a penalty on ∫(θ''')² (weight ∝ (2πk)⁶): the
/// key points are too sparse for 17 free coefficients, and the penalty picks the smoothest
/// series that passes within ~1-2° of them instead of one that rings between them.
template <std::size_t kCount>
Coeffs fit_keys(const KeyPoint (&keys)[kCount]) {
  constexpr double kLambda = 3e-9;
  const int n = static_cast<int>(kCount);
  const int p = 2 * kHarmonics + 1;
  Eigen::MatrixXd A(n, p);
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) {
    const double s = keys[i].s;
    A(i, 0) = 1.0;
    for (int k = 1; k <= kHarmonics; ++k) {
      A(i, 2 * k - 1) = std::cos(kTwoPi * k * s);
      A(i, 2 * k) = std::sin(kTwoPi * k * s);
    }
    y(i) = keys[i].deg;
  }
  Eigen::MatrixXd N = A.transpose() * A;
  for (int k = 1; k <= kHarmonics; ++k) {
    const double w = std::pow(kTwoPi * k, 6) / 2.0;
    N(2 * k - 1, 2 * k - 1) += kLambda * w;
    N(2 * k, 2 * k) += kLambda * w;
  }
  const Eigen::VectorXd c = N.ldlt().solve(A.transpose() * y);
  Coeffs out{};
  for (int i = 0; i < p; ++i) out[i] = c(i);
  return out;
}

const std::array<Coeffs, kJointsPerLeg>& mean_coeffs() {
  static const std::array<Coeffs, kJointsPerLeg> c = {fit_keys(kHipKeys), fit_keys(kKneeKeys),
                                                       fit_keys(kAnkleKeys)};
  return c;
}

/// Subject shape modes: each column is what one unit of a mode coefficient (~N(0,1)) adds to
/// the features. Every mode couples curve features with event shifts the way they co-vary in
/// real gait, so event timing is predictable from the velocity shape:
///   0 "push-off": longer stance, more hip extension and plantarflexion, later HO/TO;
///   1 "knee loading": deeper loading-response and swing knee flexion, later FF;
///   2 "hip range": larger hip excursion, slightly earlier HO/TO;
///   3 "ankle rocker": more stance dorsiflexion, earlier FF, later HO.
constexpr double kModeLoading[kSynthShapeModes][kFeatureCount] = {
    // amp hipS   hipExt kneeLR kneeSw ankDor ankPush  dFF     dHO     dTO
    {0.0, 0.00, -2.0, 0.0, 1.5, 0.0, -3.0, 0.000, 0.015, 0.012},
    {0.0, 0.03, 0.0, 4.0, 2.5, -1.0, 0.0, 0.012, 0.000, 0.000},
    {0.0, 0.10, -1.0, 0.0, 0.0, 0.0, 0.0, 0.000, -0.010, -0.006},
    {0.0, 0.00, 0.0, 0.0, 0.0, 3.0, 1.5, -0.010, 0.020, 0.000},
};
/// Effect of relative speed per unit (r − 1): faster walking enlarges hip range and knee
/// loading flexion, deepens push-off, and shortens the stance fraction (TO earlier).
constexpr double kSpeedLoading[kFeatureCount] = {0.0,  0.35, 0.0,   8.0,   2.0,
                                                 -1.5, -4.0, -0.03, -0.04, -0.06};

struct Bump {
  Feature feature;
  int joint;
  double centre;  ///< canonical stride fraction
  double width;   ///< ~standard deviation in stride fraction
};
constexpr Bump kBumps[] = {
    {kHipExt, 0, 0.52, 0.08},    {kKneeLR, 1, 0.15, 0.06},     {kKneeSwing, 1, 0.73, 0.07},
    {kAnkleDorsi, 2, 0.45, 0.07}, {kAnklePush, 2, 0.64, 0.04},
};

/// Warp kernel κ(s, f) = β(s)ᵀ D⁻¹ β(f) for the displacement basis
/// β_k(s) = [cos 2πks − 1, sin 2πks], k = 1..4, D = diag(k²) (penalizes stretch).
constexpr int kWarpHarmonics = 4;
struct WarpBasis {
  Dual c[kWarpHarmonics];  ///< cos 2πks − 1
  Dual s[kWarpHarmonics];  ///< sin 2πks
};
/// β(x) with two trig calls (angle-addition recurrence for the multiples).
WarpBasis warp_basis(Dual x) {
  const Dual c1 = cos(x * kTwoPi), s1 = sin(x * kTwoPi);
  WarpBasis b;
  Dual ck = c1, sk = s1;
  for (int k = 0; k < kWarpHarmonics; ++k) {
    b.c[k] = ck - 1.0;
    b.s[k] = sk;
    const Dual cn = ck * c1 - sk * s1;
    sk = sk * c1 + ck * s1;
    ck = cn;
  }
  return b;
}
Dual warp_kernel(const WarpBasis& a, const WarpBasis& b) {
  Dual sum = 0.0;
  for (int k = 0; k < kWarpHarmonics; ++k)
    sum += (a.c[k] * b.c[k] + a.s[k] * b.s[k]) * (1.0 / ((k + 1) * (k + 1)));
  return sum;
}

/// c = w(s) = s + δ(s): the minimum-stretch periodic displacement with δ(0) = 0 and
/// δ(f_e) = f̄_e − f_e for the three events (δ = Σ λ_e κ(·, f_e), Gλ = r, G_ij = κ(f_i, f_j)).
/// Monotone for all shifts allowed by kMaxEventShift (w' > 0.3; checked in the tests).
Dual warp(Dual s, const std::array<Dual, 3>& f) {
  const WarpBasis bf[3] = {warp_basis(f[0]), warp_basis(f[1]), warp_basis(f[2])};
  Dual G[3][3];
  Dual r[3];
  for (int i = 0; i < 3; ++i) {
    r[i] = Dual(kMeanEventFraction[i]) - f[i];
    for (int j = 0; j < 3; ++j) G[i][j] = warp_kernel(bf[i], bf[j]);
  }
  // 3x3 solve by the adjugate: G is symmetric positive definite for distinct events.
  const Dual c00 = G[1][1] * G[2][2] - G[1][2] * G[2][1];
  const Dual c01 = G[1][2] * G[2][0] - G[1][0] * G[2][2];
  const Dual c02 = G[1][0] * G[2][1] - G[1][1] * G[2][0];
  const Dual det = G[0][0] * c00 + G[0][1] * c01 + G[0][2] * c02;
  const Dual inv[3][3] = {
      {c00, G[0][2] * G[2][1] - G[0][1] * G[2][2], G[0][1] * G[1][2] - G[0][2] * G[1][1]},
      {c01, G[0][0] * G[2][2] - G[0][2] * G[2][0], G[0][2] * G[1][0] - G[0][0] * G[1][2]},
      {c02, G[0][1] * G[2][0] - G[0][0] * G[2][1], G[0][0] * G[1][1] - G[0][1] * G[1][0]}};
  const WarpBasis bs = warp_basis(s);
  Dual c = s;
  for (int e = 0; e < 3; ++e) {
    Dual lambda = 0.0;
    for (int j = 0; j < 3; ++j) lambda += inv[e][j] * r[j];
    c += lambda / det * warp_kernel(bs, bf[e]);
  }
  return c;
}

}  // namespace

Dual warp_phase(Dual s, const std::array<Dual, 3>& f) { return warp(s, f); }

void mean_curve_deg(int joint, double c, double* value, double* derivative) {
  const Coeffs& a = mean_coeffs()[joint];
  // cos/sin of k·x by the angle-addition recurrence: 2 trig calls instead of 16.
  const double x = kTwoPi * c;
  const double c1 = std::cos(x), s1 = std::sin(x);
  double ck = c1, sk = s1, v = a[0], d = 0.0;
  for (int k = 1; k <= kHarmonics; ++k) {
    v += a[2 * k - 1] * ck + a[2 * k] * sk;
    d += kTwoPi * k * (a[2 * k] * ck - a[2 * k - 1] * sk);
    const double cn = ck * c1 - sk * s1;
    sk = sk * c1 + ck * s1;
    ck = cn;
  }
  *value = v;
  *derivative = d;
}

FeatureVec<double> stride_features(const std::array<double, kSynthShapeModes>& z,
                                   double amplitude_scale, double speed_ratio) {
  FeatureVec<double> f{};
  for (int i = 0; i < kFeatureCount; ++i) {
    double x = kSpeedLoading[i] * (speed_ratio - 1.0);
    for (int m = 0; m < kSynthShapeModes; ++m) x += kModeLoading[m][i] * z[m];
    f[i] = x;
  }
  f[kAmp] = amplitude_scale;
  return f;
}

std::array<Dual, kJointsPerLeg> leg_angles_deg(Dual s, const FeatureVec<Dual>& f) {
  // Only the fractional part matters (everything is periodic); reducing keeps cos/sin exact.
  const double whole = std::floor(s.v);
  const Dual frac(s.v - whole, s.d);
  const Dual c = warp(frac, event_fractions(f));
  std::array<Dual, kJointsPerLeg> out;
  for (int j = 0; j < kJointsPerLeg; ++j) {
    double m = 0.0, dm = 0.0;
    mean_curve_deg(j, c.v, &m, &dm);
    const double mbar = mean_coeffs()[j][0];
    const Dual dev(m - mbar, dm * c.d);
    Dual scale = f[kAmp];
    if (j == 0) scale = scale * (f[kHipScale] + 1.0);
    out[j] = scale * dev + mbar;
  }
  for (const Bump& b : kBumps) {
    const double kappa = 1.0 / ((kTwoPi * b.width) * (kTwoPi * b.width));
    out[b.joint] += f[b.feature] * exp((cos((c - b.centre) * kTwoPi) - 1.0) * kappa);
  }
  return out;
}

}  // namespace gaitcast::synth_detail

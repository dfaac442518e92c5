#pragma once
/// @file synth_curves.hpp
/// @brief Internal to the synthetic generator (synth.cpp): population mean curves, subject
/// shape modes, the event-preserving time warp, and a forward-mode dual number.
///
/// One leg's angle at normalized time s ∈ [0,1) of a stride is
///   θ_j(s) = m̄_j + a·(1 + h·[j = hip])·(m_j(c) − m̄_j) + Σ_i A_i·bump_i(c),   c = w(s),
/// where m_j is the population mean (Fourier series, IC at c = 0), a an overall range scale,
/// h an extra hip range scale, bump_i a von Mises bump on a gait feature (knee loading-response
/// flexion, push-off plantarflexion, ...), and w a smooth monotone warp with w(0) = 0 that
/// maps this stride's FF/HO/TO fractions onto the population means. Because the curve features
/// live in warped time, the events stay where the curves say they are (e.g. TO just before
/// peak plantarflexion), which is the coupling between shape and event timing the gait model
/// learns (paper eq. 2, 12). Everything is periodic in s, so the velocity of a fixed shape has
/// zero mean over a stride (paper eq. 11 has no offset term).
///
/// The evaluation uses Dual numbers so the analytic time derivative (the velocity ground
/// truth) comes out of the same code as the angle, with no hand-derived chain rule to drift.

#include <array>
#include <cmath>

#include "data/synth.hpp"

namespace gaitcast::synth_detail {

/// Forward-mode dual number: value v and derivative d with respect to time.
struct Dual {
  double v = 0.0;
  double d = 0.0;
  Dual() = default;
  Dual(double value, double derivative = 0.0) : v(value), d(derivative) {}  // NOLINT implicit
};
inline Dual operator+(Dual a, Dual b) { return {a.v + b.v, a.d + b.d}; }
inline Dual operator-(Dual a, Dual b) { return {a.v - b.v, a.d - b.d}; }
inline Dual operator-(Dual a) { return {-a.v, -a.d}; }
inline Dual operator*(Dual a, Dual b) { return {a.v * b.v, a.d * b.v + a.v * b.d}; }
inline Dual operator/(Dual a, Dual b) { return {a.v / b.v, (a.d * b.v - a.v * b.d) / (b.v * b.v)}; }
inline Dual& operator+=(Dual& a, Dual b) { return a = a + b; }
inline Dual& operator-=(Dual& a, Dual b) { return a = a - b; }
inline Dual& operator*=(Dual& a, Dual b) { return a = a * b; }
inline Dual sin(Dual a) { return {std::sin(a.v), std::cos(a.v) * a.d}; }
inline Dual cos(Dual a) { return {std::cos(a.v), -std::sin(a.v) * a.d}; }
inline Dual exp(Dual a) {
  const double e = std::exp(a.v);
  return {e, e * a.d};
}
inline Dual tanh(Dual a) {
  const double t = std::tanh(a.v);
  return {t, (1.0 - t * t) * a.d};
}
inline double value(double x) { return x; }
inline double value(Dual x) { return x.v; }

/// C2 smooth step 0→1 on [0,1] (6x⁵ − 15x⁴ + 10x³), clamped outside: blends per-stride
/// parameters and ramps speed/stop without kinks in velocity or acceleration.
template <class T>
T smootherstep(T x) {
  if (value(x) <= 0.0) return T(0.0);
  if (value(x) >= 1.0) return T(1.0);
  return x * x * x * (x * (x * 6.0 - 15.0) + 10.0);
}

/// Per-stride shape parameters (one "knot" per stride; interpolated between strides).
enum Feature : int {
  kAmp = 0,     ///< overall range-of-motion scale (subject amplitude_scale)
  kHipScale,    ///< extra relative hip range
  kHipExt,      ///< deg, bump at terminal stance (negative = more hip extension)
  kKneeLR,      ///< deg, knee loading-response flexion bump
  kKneeSwing,   ///< deg, knee swing peak bump
  kAnkleDorsi,  ///< deg, ankle mid/terminal-stance dorsiflexion bump
  kAnklePush,   ///< deg, push-off bump (negative = more plantarflexion)
  kShiftFF,     ///< raw shift of the FF fraction (soft-clamped in event_fractions)
  kShiftHO,
  kShiftTO,
  kFeatureCount
};
template <class T>
using FeatureVec = std::array<T, kFeatureCount>;

/// Population mean FF, HO, TO fractions of the stride (canonical, unwarped time).
constexpr std::array<double, 3> kMeanEventFraction = {0.13, 0.42, 0.62};
/// Largest shift of an event from its mean; keeps FF < HO < TO and the warp monotone.
constexpr double kMaxEventShift = 0.06;

/// Shape parameters of one stride from the subject's mode coefficients z, its amplitude scale
/// and the relative walking speed r (speed / preferred speed) at that stride.
FeatureVec<double> stride_features(const std::array<double, kSynthShapeModes>& z,
                                   double amplitude_scale, double speed_ratio);

/// FF, HO, TO fractions of a stride with these features.
template <class T>
std::array<T, 3> event_fractions(const FeatureVec<T>& f) {
  using std::tanh;
  std::array<T, 3> out;
  for (int e = 0; e < 3; ++e)
    out[e] = kMeanEventFraction[e] + tanh(f[kShiftFF + e] * (1.0 / kMaxEventShift)) * kMaxEventShift;
  return out;
}

/// Hip, knee, ankle angles (degrees, no calibration offset) of one leg at stride fraction s
/// (any real s; periodic) with features f. Derivatives propagate through both.
std::array<Dual, kJointsPerLeg> leg_angles_deg(Dual s, const FeatureVec<Dual>& f);

/// The warp c = w(s) of a stride whose events sit at fractions f (exposed for tests).
Dual warp_phase(Dual s, const std::array<Dual, 3>& f);

/// Population mean curve m_j(c) in degrees and its derivative d/dc (degrees per stride).
void mean_curve_deg(int joint, double c, double* value, double* derivative);

}  // namespace gaitcast::synth_detail

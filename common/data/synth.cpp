/// @file synth.cpp
/// @brief synthesize_walk(): phase integration, per-stride variability, events, noise.
///
/// Pipeline (all deterministic for (subject, config); every random quantity has its own
/// stream, drawn strictly in stride or sample order, so a shorter walk is a prefix of a longer
/// one with the same seed):
///  1. relative speed r(t) (slow drift + optional step) and stop gate g(t) (1 = standing);
///  2. left phase by RK4 of ds_l/dt = (1 − g)·r^0.5 / (T_pref·J(s_l)), J a per-stride
///     stride-time jitter; s_r = s_l − Δ(s_l), Δ the per-stride left/right offset;
///  3. per-stride shape parameters per leg (subject modes + jitter + speed at that stride);
///     per-stride values sit at mid-stride phase k + 0.5 and are blended with a C2 step, so
///     angles, velocities and accelerations stay continuous across IC;
///  4. angles and their exact time derivative through Dual numbers (synth_curves.hpp);
///  5. events where the true phase crosses k + s_ev (s_ev consistent with the shape there);
///  6. sensor noise and dropouts on the copy in trial.angles_rad.

#include "data/synth.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "data/synth_curves.hpp"
#include "data/synth_rng.hpp"
#include "data/trial_io.hpp"

namespace gaitcast {
namespace {

using synth_detail::Dual;
using synth_detail::FeatureVec;
using synth_detail::kFeatureCount;
using synth_detail::Rng;
using synth_detail::Stream;
using synth_detail::smootherstep;

constexpr double kTwoPi = 6.283185307179586476925286766559;
/// T ∝ speed^-0.5: over normal speeds cadence and step length grow about equally.
constexpr double kStrideTimeSpeedExponent = 0.5;
/// Standing posture during a stop (hip, knee, ankle; degrees before calibration offsets).
constexpr double kStandingDeg[kJointsPerLeg] = {4.0, 4.0, 1.0};
/// Phase integration sub-step; the phase rate changes on the scale of a stride.
constexpr double kMaxIntegrationStep_s = 0.005;
/// Integration past the end, in preferred strides: ≥ 3 strides at the slowest allowed speed.
constexpr double kExtension_strides = 8.0;

/// Standard normal values drawn per stride k, in order of k, from one stream.
template <int D>
class KnotSeries {
 public:
  KnotSeries(Rng rng, long first) : rng_(rng), first_(first) {}
  const std::array<double, D>& at(long k) {
    while (k >= first_ + static_cast<long>(values_.size())) {
      std::array<double, D> v;
      for (double& x : v) x = rng_.normal();
      values_.push_back(v);
    }
    return values_.at(static_cast<std::size_t>(k - first_));  // k < first_ is a bug: throws
  }

 private:
  Rng rng_;
  long first_;
  std::vector<std::array<double, D>> values_;
};

/// Value at phase u of per-stride values sitting at k + 0.5, blended by a C2 smooth step.
template <std::size_t N, class Get>
std::array<Dual, N> blend_knots(Dual u, Get&& get) {
  const double x = u.v - 0.5;
  const long k = static_cast<long>(std::floor(x));
  const Dual w = smootherstep(Dual(x - static_cast<double>(k), u.d));
  // Copies: get() may grow a lazily drawn series and invalidate references.
  const auto a = get(k);
  const auto b = get(k + 1);
  std::array<Dual, N> out;
  for (std::size_t i = 0; i < N; ++i) out[i] = Dual(a[i]) + (Dual(b[i]) - Dual(a[i])) * w;
  return out;
}

/// Relative walking speed r(t) and its time derivative.
class SpeedProfile {
 public:
  SpeedProfile(const SynthConfig& c, Rng& rng) : c_(c) {
    // Three incommensurate periods give an irregular but slow drift; amplitudes sum to 1 so
    // |drift| ≤ speed_drift.
    const double ratio[3] = {1.0, 0.53, 0.29}, amp[3] = {0.6, 0.25, 0.15};
    for (int j = 0; j < 3; ++j) {
      omega_[j] = kTwoPi / (c.speed_drift_period_s * ratio[j]);
      amp_[j] = c.speed_drift * amp[j];
      phase_[j] = kTwoPi * rng.uniform();
    }
  }
  Dual at(double t) const {
    Dual r(1.0);
    for (int j = 0; j < 3; ++j) r += sin(Dual(omega_[j] * t + phase_[j], omega_[j])) * amp_[j];
    if (c_.speed_step_at_s >= 0.0) {
      const Dual x((t - c_.speed_step_at_s) / c_.speed_step_ramp_s, 1.0 / c_.speed_step_ramp_s);
      r *= smootherstep(x) * (c_.speed_step_ratio - 1.0) + 1.0;
    }
    return r * c_.speed_ratio;
  }

 private:
  const SynthConfig& c_;
  double omega_[3], amp_[3], phase_[3];
};

/// Stop gate g(t): 0 walking, 1 standing still, C2 ramps in between.
Dual stop_gate(const SynthConfig& c, double t) {
  if (c.stop_at_s < 0.0) return Dual(0.0);
  const double rho = c.stop_ramp_s;
  const Dual down = smootherstep(Dual((t - c.stop_at_s) / rho, 1.0 / rho));
  const Dual up = smootherstep(Dual((t - c.stop_at_s - rho - c.stop_duration_s) / rho, 1.0 / rho));
  return down - up;
}

/// Time at which a sampled monotone phase u (with rates ud) reaches `target`: cubic Hermite
/// between the bracketing samples, solved by bisection. NaN when outside the sampled range.
double crossing_time(const Eigen::VectorXd& t, const Eigen::VectorXd& u, const Eigen::VectorXd& ud,
                     double target) {
  const Eigen::Index n = u.size();
  if (n < 2 || target < u(0) || target > u(n - 1)) return std::numeric_limits<double>::quiet_NaN();
  const double* begin = u.data();
  Eigen::Index i = std::lower_bound(begin, begin + n, target) - begin;  // first u(i) >= target
  if (i == 0) return t(0);
  --i;
  const double h = t(i + 1) - t(i);
  const double p0 = u(i), p1 = u(i + 1), m0 = ud(i) * h, m1 = ud(i + 1) * h;
  auto hermite = [&](double x) {
    const double x2 = x * x, x3 = x2 * x;
    return (2 * x3 - 3 * x2 + 1) * p0 + (x3 - 2 * x2 + x) * m0 + (-2 * x3 + 3 * x2) * p1 +
           (x3 - x2) * m1;
  };
  double lo = 0.0, hi = 1.0;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (hermite(mid) < target ? lo : hi) = mid;
  }
  return t(i) + 0.5 * (lo + hi) * h;
}

/// One leg's per-stride shape parameters, stride k at index k - first.
struct LegShapes {
  long first = 0;
  std::vector<FeatureVec<double>> knots;
  const FeatureVec<double>& at(long k) const { return knots.at(static_cast<std::size_t>(k - first)); }
};

LegShapes leg_shapes(const SynthSubject& subject, const SynthConfig& config, Rng rng,
                     const Eigen::VectorXd& t, const Eigen::VectorXd& u, const Eigen::VectorXd& ud,
                     const SpeedProfile& speed) {
  std::array<double, kSynthShapeModes> z_subject{};
  for (std::size_t m = 0; m < subject.shape_modes.size(); ++m) z_subject[m] = subject.shape_modes[m];
  LegShapes s;
  s.first = static_cast<long>(std::floor(u(0))) - 2;
  const long last = static_cast<long>(std::floor(u(u.size() - 1))) + 2;
  KnotSeries<kSynthShapeModes> jitter(rng, s.first);
  for (long k = s.first; k <= last; ++k) {
    // Speed where the stride's knot (mid-stride) is passed; clamped to the walk's ends.
    double tk = crossing_time(t, u, ud, static_cast<double>(k) + 0.5);
    if (std::isnan(tk)) tk = (k + 0.5 < u(0)) ? t(0) : t(t.size() - 1);
    std::array<double, kSynthShapeModes> z;
    for (int m = 0; m < kSynthShapeModes; ++m) z[m] = z_subject[m] + config.shape_jitter * jitter.at(k)[m];
    s.knots.push_back(synth_detail::stride_features(z, subject.amplitude_scale, speed.at(tk).v));
  }
  return s;
}

FeatureVec<Dual> features_at(const LegShapes& shapes, Dual u) {
  return blend_knots<kFeatureCount>(u, [&](long k) -> const FeatureVec<double>& { return shapes.at(k); });
}

/// Events of one leg: IC where u crosses k, FF/HO/TO where it crosses k + s_ev with s_ev the
/// fixed point of s_ev = f_ev(shape at k + s_ev) + jitter (the shape drifts within a stride).
void leg_events(Leg leg, const LegShapes& shapes, KnotSeries<3>& jitter, double event_jitter,
                const Eigen::VectorXd& t, const Eigen::VectorXd& u, const Eigen::VectorXd& ud,
                std::vector<EventMark>& out) {
  const long k0 = shapes.first + 1;
  const long k1 = shapes.first + static_cast<long>(shapes.knots.size()) - 2;
  for (long k = k0; k <= k1; ++k) {
    const double tic = crossing_time(t, u, ud, static_cast<double>(k));
    if (!std::isnan(tic)) out.push_back({tic, leg, GaitEvent::IC});
    const std::array<double, 3>& j = jitter.at(k);
    for (int e = 0; e < 3; ++e) {
      double x = static_cast<double>(k) + synth_detail::kMeanEventFraction[e];
      for (int it = 0; it < 100; ++it) {
        const FeatureVec<Dual> f = features_at(shapes, Dual(x));
        const double next = static_cast<double>(k) + synth_detail::event_fractions(f)[e].v +
                            event_jitter * j[e];
        const bool done = std::abs(next - x) < 1e-13;
        x = next;
        if (done) break;
      }
      const double te = crossing_time(t, u, ud, x);
      if (!std::isnan(te)) out.push_back({te, leg, kModelledEvents[e]});
    }
  }
}

}  // namespace

SynthTrial synthesize_walk(const SynthSubject& subject, const SynthConfig& config) {
  validate_synth_subject(subject);
  validate_synth_config(config);
  const std::uint64_t seed = config.seed;
  const std::string& id = subject.subject_id;

  const Eigen::Index n = static_cast<Eigen::Index>(std::floor(config.duration_s * config.rate_hz + 1e-9)) + 1;
  const double dt = 1.0 / config.rate_hz;
  // The phase is integrated a few strides past the end so the last strides' shapes (which
  // depend on the speed when their mid-stride is passed) are the same as in a longer walk.
  const Eigen::Index m = n + static_cast<Eigen::Index>(std::ceil(kExtension_strides * subject.preferred_stride_s * config.rate_hz));
  Eigen::VectorXd t(m);
  for (Eigen::Index i = 0; i < m; ++i) t(i) = static_cast<double>(i) * dt;

  // 1-2. Speed, stop gate, left phase.
  Rng walk_rng = synth_detail::make_rng(seed, id, Stream::Walk);
  const SpeedProfile speed(config, walk_rng);
  const double u_start = walk_rng.uniform();
  // Timing knots follow the left phase only (u_start ∈ [0,1) needs knots from k = -1).
  KnotSeries<2> timing(synth_detail::make_rng(seed, id, Stream::Timing), -2);
  auto timing_at = [&](Dual u) {  // {stride-time factor J, left/right offset Δ} at phase u
    const std::array<Dual, 2> e = blend_knots<2>(u, [&](long k) -> const std::array<double, 2>& { return timing.at(k); });
    return std::array<Dual, 2>{exp(e[0] * config.stride_jitter),
                               e[1] * config.phase_offset_jitter + subject.phase_offset};
  };
  auto phase_rate = [&](double time, double u) {
    const double walking = 1.0 - stop_gate(config, time).v;
    const double r = speed.at(time).v;
    return walking * std::pow(r, kStrideTimeSpeedExponent) / (subject.preferred_stride_s * timing_at(Dual(u))[0].v);
  };
  Eigen::VectorXd ul(m), udl(m), ur(m), udr(m);
  ul(0) = u_start;
  const int substeps = static_cast<int>(std::ceil(dt / kMaxIntegrationStep_s - 1e-9));
  const double h = dt / substeps;
  for (Eigen::Index i = 0; i + 1 < m; ++i) {
    double u = ul(i), tt = t(i);
    for (int s = 0; s < substeps; ++s, tt += h) {  // classic RK4
      const double k1 = phase_rate(tt, u);
      const double k2 = phase_rate(tt + h / 2, u + h / 2 * k1);
      const double k3 = phase_rate(tt + h / 2, u + h / 2 * k2);
      const double k4 = phase_rate(tt + h, u + h * k3);
      u += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    ul(i + 1) = u;
  }
  SynthTrial st;
  SynthTruth& truth = st.truth;
  truth.phase_rate_hz.resize(n);
  truth.stride_time_s.resize(n);
  truth.speed_ratio.resize(n);
  for (Eigen::Index i = 0; i < m; ++i) {
    udl(i) = phase_rate(t(i), ul(i));
    const Dual s_r = Dual(ul(i), udl(i)) - timing_at(Dual(ul(i), udl(i)))[1];
    ur(i) = s_r.v;
    udr(i) = s_r.d;
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    truth.phase_rate_hz(i) = udl(i);
    truth.stride_time_s(i) = udl(i) > 0.0 ? 1.0 / udl(i) : std::numeric_limits<double>::infinity();
    truth.speed_ratio(i) = speed.at(t(i)).v;
  }
  truth.phase_l = ul.head(n);
  truth.phase_r = ur.head(n);

  // 3. Per-stride shapes, one series per leg.
  const LegShapes shapes[kLegs] = {
      leg_shapes(subject, config, synth_detail::make_rng(seed, id, Stream::ShapeL), t, ul, udl, speed),
      leg_shapes(subject, config, synth_detail::make_rng(seed, id, Stream::ShapeR), t, ur, udr, speed)};

  // 4. Noise-free angles and exact velocities.
  truth.angles_rad.resize(n, kChannels);
  truth.velocity.resize(n, kChannels);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Dual g = stop_gate(config, t(i));
    for (Leg leg : kAllLegs) {
      const Dual u = leg == Leg::Left ? Dual(ul(i), udl(i)) : Dual(ur(i), udr(i));
      const auto gait = synth_detail::leg_angles_deg(u, features_at(shapes[static_cast<int>(leg)], u));
      for (Joint joint : kAllJoints) {
        const int j = static_cast<int>(joint), c = channel(leg, joint);
        const Dual angle = (Dual(1.0) - g) * gait[j] + g * kStandingDeg[j];
        truth.angles_rad(i, c) = (angle.v + subject.angle_offset_deg[c]) * kDegToRad;
        truth.velocity(i, c) = angle.d * kDegToRad;
      }
    }
  }

  // 5. Events from the true phase.
  Trial& trial = st.trial;
  for (Leg leg : kAllLegs) {
    const bool left = leg == Leg::Left;
    KnotSeries<3> jitter(synth_detail::make_rng(seed, id, left ? Stream::EventL : Stream::EventR),
                         shapes[left ? 0 : 1].first);
    leg_events(leg, shapes[left ? 0 : 1], jitter, config.event_jitter, t, left ? ul : ur,
               left ? udl : udr, trial.events);
  }
  // Events of the extension are not part of this walk.
  const double t_end = t(n - 1);
  trial.events.erase(std::remove_if(trial.events.begin(), trial.events.end(),
                                    [&](const EventMark& e) { return e.time_s > t_end; }),
                     trial.events.end());
  std::stable_sort(trial.events.begin(), trial.events.end(), [](const EventMark& a, const EventMark& b) {
    if (a.time_s != b.time_s) return a.time_s < b.time_s;
    if (a.leg != b.leg) return a.leg < b.leg;
    return a.event < b.event;
  });

  // 6. Measurement: calibration offsets are in the truth already; add noise and dropouts.
  trial.subject_id = id;
  trial.trial_name = id + "_" + config.trial_suffix;
  trial.rate_hz = config.rate_hz;
  trial.time_s = t.head(n);
  trial.angles_rad = truth.angles_rad;
  Rng noise = synth_detail::make_rng(seed, id, Stream::Noise);
  const double sigma = config.noise_deg * kDegToRad;
  for (Eigen::Index i = 0; i < n; ++i)
    for (int c = 0; c < kChannels; ++c) trial.angles_rad(i, c) += sigma * noise.normal();
  truth.dropped.assign(static_cast<std::size_t>(n), false);
  if (config.dropout_rate_hz > 0.0) {
    Rng drops = synth_detail::make_rng(seed, id, Stream::Dropout);
    for (double start = 0.0;;) {
      start += -std::log(1.0 - drops.uniform()) / config.dropout_rate_hz;  // Poisson arrivals
      if (start > t(n - 1)) break;
      const auto first = static_cast<Eigen::Index>(std::ceil(start * config.rate_hz - 1e-9));
      // At least one sample per dropout, even when dropout_length_s < 1/rate_hz.
      const Eigen::Index count = std::max<Eigen::Index>(
          1, static_cast<Eigen::Index>(std::ceil(config.dropout_length_s * config.rate_hz - 1e-9)));
      for (Eigen::Index i = first; i < std::min(n, first + count); ++i) {
        truth.dropped[static_cast<std::size_t>(i)] = true;
        trial.angles_rad.row(i).setConstant(std::numeric_limits<double>::quiet_NaN());
      }
    }
  }
  return st;
}

void write_synth_trial(const SynthTrial& st, const std::string& dir) {
  // Dropped samples are NaN in memory (for streaming tests) but the file format forbids
  // NaN, so they are written as the noise-free truth.
  Trial file_trial = st.trial;
  for (Eigen::Index i = 0; i < file_trial.samples(); ++i)
    if (!file_trial.angles_rad.row(i).allFinite()) file_trial.angles_rad.row(i) = st.truth.angles_rad.row(i);
  write_trial_csv(file_trial, dir);

  const std::string path = (std::filesystem::path(dir) / (st.trial.trial_name + "_truth.csv")).string();
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw std::runtime_error(path + ": cannot open for writing");
  bool ok = std::fprintf(f, "time_s,s_l,s_r,stride_time_s\n") > 0;
  for (Eigen::Index i = 0; ok && i < st.trial.samples(); ++i)
    ok = std::fprintf(f, "%.6f,%.10f,%.10f,%.10g\n", st.trial.time_s(i), st.truth.phase_l(i),
                      st.truth.phase_r(i), st.truth.stride_time_s(i)) > 0;
  ok = (std::fclose(f) == 0) && ok;
  if (!ok) throw std::runtime_error(path + ": write failed");
}

}  // namespace gaitcast

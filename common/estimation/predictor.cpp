#include "estimation/predictor.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gaitcast {

const char* to_string(EventRule r) { return r == EventRule::NextCycle ? "next-cycle" : "grace"; }

EventRule parse_event_rule(const std::string& text) {
  if (text == "next-cycle" || text == "eq36") return EventRule::NextCycle;
  if (text == "grace") return EventRule::Grace;
  throw std::invalid_argument("event rule = '" + text + "' is invalid (allowed: next-cycle, grace)");
}

Predictor::Predictor(const GaitModel& model, const PredictorConfig& cfg) : model_(model), mm_(model), cfg_(cfg) {
  if (!(cfg.grace >= 0.0 && cfg.grace < 0.5)) {
    throw std::invalid_argument("predictor config: grace = " + std::to_string(cfg.grace) + " is invalid (allowed: [0, 0.5))");
  }
}

double Predictor::quad(const GaitEstimate& est, const double* g) const {
  // g^T P g without temporaries (P is column-major).
  const Eigen::Index n = est.P.rows();
  double sum = 0.0;
  for (Eigen::Index c = 0; c < n; ++c) {
    if (g[c] == 0.0) continue;
    double col = 0.0;
    for (Eigen::Index r = 0; r < n; ++r) col += est.P(r, c) * g[r];
    sum += col * g[c];
  }
  return std::max(0.0, sum);
}

SignalPrediction Predictor::angle(const GaitEstimate& est, double angle_now, int leg, int j, double h,
                                  const Eigen::Map<Eigen::MatrixXd>& fut, const Eigen::Map<Eigen::MatrixXd>& now,
                                  const MeasurementModel::Projection& proj, double* g) const {
  const int m = model_.modes();
  const int n2k = model_.basis().size();
  const double v = est.x(kIdxV);
  const Eigen::Map<const Eigen::VectorXd> c(proj.c[j], n2k);
  const double F = fut.row(0).dot(c), f = fut.row(1).dot(c);
  const double Fnow = now.row(0).dot(c), fnow = now.row(1).dot(c);
  // Angle: q_now + F(s_fut) - F(s_now), eq. (31)-(34).
  SignalPrediction out;
  out.value = angle_now + F - Fnow;
  std::fill(g, g + 64 + 3, 0.0);
  g[kIdxV] = f * h;
  g[kIdxSl] = f - fnow;
  g[kIdxDs] = (leg == 1 ? -1.0 : 0.0) * (f - fnow);
  if (m > 0) {
    std::array<double, 2 * kMaxHarmonics> diffbuf{};
    std::array<double, 64> rowbuf{};
    Eigen::Map<Eigen::RowVectorXd> diff(diffbuf.data(), n2k);
    Eigen::Map<Eigen::RowVectorXd> row(rowbuf.data(), m);
    diff = fut.row(0) - now.row(0);
    row.noalias() = diff * model_.joint_coefficients().middleCols(j * (m + 1), m);
    for (int i = 0; i < m; ++i) g[kIdxLatent + i] = row(i);
  }
  const double c2 = std::max(1.0, est.variance_scale);  // see GaitEstimate::variance_scale
  const double model_var = model_.sigma2() * v * std::abs(h) / model_.hyperparameters().points;
  out.std = model_.calibration().angle * std::sqrt(c2 * (quad(est, g) + model_var));  // G10 factor
  return out;
}

void Predictor::predict_angles(const GaitEstimate& est, const Vector6& angle_now, double h,
                               std::array<SignalPrediction, kChannels>& out) const {
  const int n2k = model_.basis().size();
  const double v = est.x(kIdxV);
  MeasurementModel::Projection proj;
  mm_.project(est.x.data() + kIdxLatent, proj);
  std::array<double, 2 * 2 * kMaxHarmonics> fut_buf{}, now_buf{};
  Eigen::Map<Eigen::MatrixXd> fut(fut_buf.data(), 2, n2k);
  Eigen::Map<Eigen::MatrixXd> now(now_buf.data(), 2, n2k);
  std::array<double, 64 + 3> g{};
  for (int leg = 0; leg < kLegs; ++leg) {
    const double s_now = est.x(kIdxSl) - (leg == 1 ? est.x(kIdxDs) : 0.0);
    model_.basis().eval_orders(s_now + v * h, -1, 0, fut);  // eq. (32)-(33)
    model_.basis().eval_orders(s_now, -1, 0, now);
    for (int j = 0; j < kJointsPerLeg; ++j) {
      const int ch = leg * kJointsPerLeg + j;
      out[static_cast<std::size_t>(ch)] = angle(est, angle_now(ch), leg, j, h, fut, now, proj, g.data());
    }
  }
}

void Predictor::predict(const GaitEstimate& est, const Vector6& angle_now, double h, HorizonPrediction& out) const {
  const int m = model_.modes();
  const int n2k = model_.basis().size();
  const Eigen::MatrixXd& C = model_.joint_coefficients();
  const double v = est.x(kIdxV);
  const double sigma2 = model_.sigma2();
  MeasurementModel::Projection proj;
  mm_.project(est.x.data() + kIdxLatent, proj);
  out.horizon_s = h;
  const double c2 = std::max(1.0, est.variance_scale);  // see GaitEstimate::variance_scale
  const UncertaintyCalibration& cal = model_.calibration();  // G10: factors learned by cross-validation
  // Basis rows for orders -1..3 at the future phase and -1..0 at the current phase.
  std::array<double, 5 * 2 * kMaxHarmonics> fut_buf{};
  std::array<double, 2 * 2 * kMaxHarmonics> now_buf{};
  Eigen::Map<Eigen::MatrixXd> fut(fut_buf.data(), 5, n2k);
  Eigen::Map<Eigen::MatrixXd> now(now_buf.data(), 2, n2k);
  std::array<double, 64 + 3> g{};  // gradient workspace (n <= 67)
  std::array<double, 64> rowbuf{};
  std::array<double, 2 * kMaxHarmonics> diffbuf{};
  Eigen::Map<Eigen::RowVectorXd> diff(diffbuf.data(), n2k);
  for (int leg = 0; leg < kLegs; ++leg) {
    const double s_now = est.x(kIdxSl) - (leg == 1 ? est.x(kIdxDs) : 0.0);
    const double s_fut = s_now + v * h;  // eq. (32)-(33)
    model_.basis().eval_orders(s_fut, -1, 3, fut);
    model_.basis().eval_orders(s_now, -1, 0, now);
    for (int j = 0; j < kJointsPerLeg; ++j) {
      const Eigen::Map<const Eigen::VectorXd> c(proj.c[j], n2k);
      double F[5];  // f^(p) at s_fut for p = -1..3
      for (int p = 0; p < 5; ++p) F[p] = fut.row(p).dot(c);
      const auto Cj = C.middleCols(j * (m + 1), m);
      JointPrediction& jp = out.channel[static_cast<std::size_t>(leg * kJointsPerLeg + j)];
      const double sign_ds = leg == 1 ? -1.0 : 0.0;
      Eigen::Map<Eigen::RowVectorXd> row(rowbuf.data(), m);
      jp.angle = angle(est, angle_now(leg * kJointsPerLeg + j), leg, j, h, fut, now, proj, g.data());

      // Velocity, acceleration, jerk: v^(p+1) f^(p)(s_fut), p = 0, 1, 2.
      SignalPrediction* sig[3] = {&jp.velocity, &jp.acceleration, &jp.jerk};
      double vp = v;  // v^(p+1)
      for (int p = 0; p < 3; ++p) {
        const double fp = F[p + 1], fp1 = F[p + 2];
        sig[p]->value = vp * fp;
        g.fill(0.0);
        g[kIdxV] = (p + 1) * (vp / v) * fp + vp * fp1 * h;
        g[kIdxSl] = vp * fp1;
        g[kIdxDs] = sign_ds * vp * fp1;
        if (m > 0) {
          diff = vp * fut.row(p + 1);
          row.noalias() = diff * Cj;
          for (int i = 0; i < m; ++i) g[static_cast<std::size_t>(kIdxLatent + i)] = row(i);
        }
        const double model_var = p == 0 ? v * v * sigma2 : 0.0;  // eq. (28)
        sig[p]->std = (p == 0 ? cal.velocity : 1.0) * std::sqrt(c2 * (quad(est, g.data()) + model_var));
        vp *= v;
      }
    }
  }
}

void Predictor::predict_events(const GaitEstimate& est, EventPrediction& out) const {
  predict_events(est, cfg_.rule, out);
}

namespace {

/// G11: the foot sensor's own forecast (last sensed event of the kind + whole sensed strides)
/// fused with the model's by inverse variance, when both refer to the same event.
void fuse_sensed_timing(const SensedTiming& st, GaitEvent ev, double t_now, EventTiming& et) {
  const auto k = static_cast<std::size_t>(ev);
  // G13: the model's forecast errors near the lead, as seen on this subject's sensed events:
  // remove their mean and widen to their spread, in proportion to how far ahead this forecast is.
  if (std::isfinite(st.forecast_bias_s[k]) && et.time_to_s > 0.0) {
    const double scale = std::min(et.time_to_s / kForecastLeadS, 2.0);
    et.at_s -= scale * st.forecast_bias_s[k];
    et.time_to_s = et.at_s - t_now;
    et.std_s = std::max(et.std_s, scale * st.forecast_sd_s[k]);
  }
  const double last = st.last_s[k];
  const double T = st.stride_s;
  if (!std::isfinite(last) || !std::isfinite(T) || !(T > 0.0) || !(st.stride_std_s > 0.0) || !(et.std_s > 0.0)) return;
  const double n = std::max(1.0, std::round((et.at_s - last) / T));
  const double t_timer = last + n * T;
  if (std::abs(t_timer - et.at_s) > 0.25 * T) return;  // not the same event: keep the model's
  const double var_timer = n * n * st.stride_std_s * st.stride_std_s;
  const double var_model = et.std_s * et.std_s;
  const double w = var_timer / (var_timer + var_model);  // weight of the model
  et.at_s = w * et.at_s + (1.0 - w) * t_timer;
  et.time_to_s = et.at_s - t_now;
  et.std_s = std::sqrt(var_model * var_timer / (var_model + var_timer));
}

/// G16: an event the leg's sensor reports but has not reported since the leg's last reported IC
/// (nor any later event of that stance) has not happened: this stride's occurrence is not before
/// t_now. Clamped, not conditioned: the calibrated sigma is too wide for a truncated normal's mean.
void keep_unreported_event_ahead(const SensedTiming& st, GaitEvent ev, double v, double t_now, EventTiming& et) {
  constexpr auto kIC = static_cast<std::size_t>(GaitEvent::IC);
  const auto k = static_cast<std::size_t>(ev);
  if (ev == GaitEvent::IC || !st.reports[k] || !st.reports[kIC] || !(v > 0.0)) return;
  const double ic = st.reported_s[kIC], stride = 1.0 / v;
  if (!std::isfinite(ic) || !(t_now - ic < stride)) return;
  for (std::size_t later = k; later < static_cast<std::size_t>(kEvents); ++later)  // reported this stance
    if (std::isfinite(st.reported_s[later]) && st.reported_s[later] >= ic) return;
  double mu = et.at_s;
  if (mu - stride > ic) mu -= stride;  // the forecast passed this stride's event and wrapped
  et.at_s = std::max(t_now, mu);
  et.time_to_s = et.at_s - t_now;
}

}  // namespace

void Predictor::predict_events(const GaitEstimate& est, EventRule rule, EventPrediction& out) const {
  const int m = model_.modes();
  const double v = est.x(kIdxV);
  const auto xstar = est.x.segment(kIdxLatent, m);
  const double c2 = std::max(1.0, est.variance_scale);  // see GaitEstimate::variance_scale
  std::array<double, 64 + 3> g{};
  for (int leg = 0; leg < kLegs; ++leg) {
    const double s = est.x(kIdxSl) - (leg == 1 ? est.x(kIdxDs) : 0.0);
    const double frac = s - std::floor(s);
    for (GaitEvent ev : kAllEvents) {
      EventTiming& et = out.legs[static_cast<std::size_t>(leg)][static_cast<std::size_t>(ev)];
      et.available = model_.has_event(ev);
      if (!et.available) {
        et = EventTiming{};
        continue;
      }
      // eq. (35), plus the subject's timing learned from sensed events (docs/method.md G9)
      const double s_ev = model_.event_phase(ev, xstar) + est.event_phase_offset[leg][static_cast<std::size_t>(ev)];
      double dphase = s_ev - frac;
      // eq. (36) wraps into [0, 1); the grace rule into [-grace, 1 - grace).
      const double lo = rule == EventRule::NextCycle ? 0.0 : -cfg_.grace;
      dphase -= std::floor(dphase - lo);
      et.phase = s_ev;
      et.time_to_s = dphase / v;
      et.at_s = est.t_s + et.time_to_s;
      g.fill(0.0);
      g[kIdxV] = -et.time_to_s / v;
      g[kIdxSl] = -1.0 / v;
      g[kIdxDs] = leg == 1 ? 1.0 / v : 0.0;
      if (m > 0 && ev != GaitEvent::IC) {
        const Eigen::MatrixXd& H = model_.event_modes();
        const int e = model_event_index(ev);
        for (int i = 0; i < m; ++i) g[static_cast<std::size_t>(kIdxLatent + i)] = H(e, i) / v;
      }
      et.std_s = model_.calibration().event[static_cast<std::size_t>(ev)] *
                 std::sqrt(c2 * (quad(est, g.data()) + model_.event_noise_variance(ev) / (v * v)));
      const SensedTiming& st = est.sensed_timing[static_cast<std::size_t>(leg)];
      fuse_sensed_timing(st, ev, est.t_s, et);
      keep_unreported_event_ahead(st, ev, v, est.t_s, et);
    }
  }
}

}  // namespace gaitcast

#include "svc/conversions.hpp"

#include <cmath>

namespace gaitcast::svc {

namespace {
bool finite(double x) { return std::isfinite(x); }

template <class Seq>
bool all_finite(const Seq& s) {
  for (double x : s) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

template <class Seq>
bool nan_or_within(const Seq& s, double lo, double hi) {
  for (double x : s) {
    if (!std::isnan(x) && !(x >= lo && x <= hi)) return false;
  }
  return true;
}

// The estimator publishes a sensed stride and its spread together, and a forecast bias with its
// spread (SensedTiming); one without the other would make G11/G13 NaN.
template <class Seq>
bool both_or_neither(const Seq& a, const Seq& b) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::isnan(a[i]) != std::isnan(b[i])) return false;
  }
  return true;
}

template <class Seq>
bool all_within(const Seq& s, double limit) {
  for (double x : s) {
    if (!(std::fabs(x) <= limit)) return false;
  }
  return true;
}

// Plausibility limits for a GaitState from the wire. A foreign or broken writer can send finite
// values that make the predictor overflow (time to event = phase / v, stamps + horizon in ns),
// so states far outside anything an estimator produces are refused rather than trusted.
// Generous on purpose: the estimator bounds v to [0.4, 1.5] Hz and |x*| to 5 by default.
constexpr double kMinStrideHz = 0.05;     // a 20 s stride: nobody walks slower
constexpr double kMaxStrideHz = 10.0;     // a 0.1 s stride: nobody runs faster
constexpr double kMaxLatent = 1e3;        // latent variables are in prior standard deviations
constexpr double kMaxCovariance = 1e6;    // |P_ij|; the prior of a latent is 1
constexpr double kMaxPhase = 1e9;         // s_l grows by v per second: ~30 years of walking
constexpr double kMaxVarianceScale = 1e6;
constexpr double kMaxEventOffset = 0.5;   // cycles; G9 bounds them by timing_max_cycles <= 0.3
// G11 sensed timing: NaN means "not known yet"; finite values must be a possible walk.
constexpr double kMaxEventAgeS = 1e6;
constexpr double kMinSensedStrideS = 0.1, kMaxSensedStrideS = 20.0;  // as kMaxStrideHz / kMinStrideHz
// G13 forecast errors: only errors within 0.5 kForecastLeadS of a forecast are counted.
constexpr double kMaxForecastErrorS = 1.0;
}  // namespace

std::uint8_t to_mask(const std::array<bool, 6>& flags) {
  std::uint8_t mask = 0;
  for (int c = 0; c < kChannels; ++c) {
    if (flags[static_cast<std::size_t>(c)]) mask = static_cast<std::uint8_t>(mask | (1u << c));
  }
  return mask;
}

void from_mask(std::uint8_t mask, std::array<bool, 6>& flags) {
  for (int c = 0; c < kChannels; ++c) flags[static_cast<std::size_t>(c)] = (mask >> c) & 1u;
}

std::optional<Reason> from_msg(const msg::JointState& m, std::int64_t origin_ns, JointInput& out) {
  if (m.subject_id().size() == 0) return Reason::kBadId;
  const std::uint8_t vmask = to_mask(m.velocity_valid());
  if (vmask == 0) return Reason::kNoValidChannel;
  const std::uint8_t amask = to_mask(m.angle_valid());
  for (int c = 0; c < kChannels; ++c) {
    const auto i = static_cast<std::size_t>(c);
    if (((vmask >> c) & 1u) && !finite(m.velocity_rad_s()[i])) return Reason::kNonFinite;
    if (((amask >> c) & 1u) && !finite(m.angle_rad()[i])) return Reason::kNonFinite;
  }
  std::int64_t since_origin_ns = 0;
  // A stamp ~292 years away from the stream's first one cannot be subtracted in int64.
  if (__builtin_sub_overflow(m.stamp_ns(), origin_ns, &since_origin_ns)) return Reason::kImplausible;
  out.velocity.t_s = static_cast<double>(since_origin_ns) * 1e-9;
  out.velocity.valid = vmask;
  out.angle_valid = amask;
  for (int c = 0; c < kChannels; ++c) {
    const auto i = static_cast<std::size_t>(c);
    out.velocity.z(c) = ((vmask >> c) & 1u) ? m.velocity_rad_s()[i] : 0.0;
    out.angle_rad(c) = ((amask >> c) & 1u) ? m.angle_rad()[i] : 0.0;
  }
  return std::nullopt;
}

msg::EstimatorMode to_msg(EstimatorMode mode) {
  switch (mode) {
    case EstimatorMode::WaitingForData: return msg::ESTIMATOR_WAITING_FOR_DATA;
    case EstimatorMode::Initializing: return msg::ESTIMATOR_INITIALIZING;
    case EstimatorMode::NotWalking: return msg::ESTIMATOR_NOT_WALKING;
    case EstimatorMode::Tracking: return msg::ESTIMATOR_TRACKING;
  }
  return msg::ESTIMATOR_WAITING_FOR_DATA;
}

EstimatorMode from_msg(msg::EstimatorMode mode) {
  switch (mode) {
    case msg::ESTIMATOR_WAITING_FOR_DATA: return EstimatorMode::WaitingForData;
    case msg::ESTIMATOR_INITIALIZING: return EstimatorMode::Initializing;
    case msg::ESTIMATOR_NOT_WALKING: return EstimatorMode::NotWalking;
    case msg::ESTIMATOR_TRACKING: return EstimatorMode::Tracking;
  }
  return EstimatorMode::WaitingForData;
}

msg::SolverStatus to_msg(SolverStatus status, EstimatorMode mode) {
  switch (status) {
    case SolverStatus::NotRun:
      return mode == EstimatorMode::Tracking ? msg::SOLVER_NOT_RUN : msg::SOLVER_INITIALIZING;
    case SolverStatus::Success:
    case SolverStatus::FtolReached:
    case SolverStatus::XtolReached:
    case SolverStatus::StopvalReached: return msg::SOLVER_CONVERGED;
    case SolverStatus::MaxEvalReached: return msg::SOLVER_MAX_ITERATIONS;
    case SolverStatus::MaxTimeReached: return msg::SOLVER_MAX_TIME;
    case SolverStatus::RoundoffLimited: return msg::SOLVER_ROUNDOFF_LIMITED;
    case SolverStatus::ForcedStop:
    case SolverStatus::Failure:
    case SolverStatus::InvalidArgs:
    case SolverStatus::OutOfMemory: return msg::SOLVER_FAILED;
  }
  return msg::SOLVER_FAILED;
}

void to_msg(const GaitEstimate& est, const Vector6& angle_rad, std::uint8_t angle_valid,
            const StateMeta& meta, msg::GaitState& out) {
  const int n = static_cast<int>(est.x.size());
  const int m = n - kIdxLatent;
  out.seq(meta.seq);
  out.stamp_ns(meta.stamp_ns);
  out.wall_stamp_ns(meta.wall_stamp_ns);
  out.joint_seq(meta.joint_seq);
  out.joint_publish_mono_ns(meta.joint_publish_mono_ns);
  out.mode(to_msg(est.mode));
  out.v_hz(est.v());
  out.v_std_hz(est.std_of(kIdxV));
  out.s_l(est.s_l());
  out.s_l_std(est.std_of(kIdxSl));
  out.s_r(est.s_r());
  out.s_r_std(est.s_r_std());
  out.phase_offset(est.x(kIdxDs));
  auto& xs = out.x_star();
  auto& xs_std = out.x_star_std();
  xs.resize(static_cast<std::size_t>(m));
  xs_std.resize(static_cast<std::size_t>(m));
  for (int i = 0; i < m; ++i) {
    xs[static_cast<std::size_t>(i)] = est.x(kIdxLatent + i);
    xs_std[static_cast<std::size_t>(i)] = est.std_of(kIdxLatent + i);
  }
  auto& cov = out.covariance();
  cov.resize(static_cast<std::size_t>(n * (n + 1) / 2));
  std::size_t k = 0;
  for (int r = 0; r < n; ++r)
    for (int c = r; c < n; ++c) cov[k++] = est.P(r, c);
  for (int c = 0; c < kChannels; ++c) {
    out.angle_rad()[static_cast<std::size_t>(c)] = angle_rad(c);
    out.angle_valid()[static_cast<std::size_t>(c)] = (angle_valid >> c) & 1u;
  }
  out.solver_status(to_msg(est.status, est.mode));
  out.solver_code(static_cast<std::int32_t>(est.status));
  out.cost(est.cost);
  out.iterations(static_cast<std::uint32_t>(std::max(0, est.evaluations)));
  out.nis(est.nis);
  out.nis_dof(static_cast<std::uint32_t>(std::max(0, est.nis_dof)));
  out.nis_window_per_dof(est.nis_window_per_dof);
  out.conforming(est.conforming);
  out.variance_scale(est.variance_scale);
  out.compute_ns(meta.compute_ns);
  out.locked(est.locked() && !meta.bridging_gap);
  out.diverged(est.diverged);
  out.reinitialized(est.reinitialized);
  out.after_gap(est.after_gap);
  out.bridging_gap(meta.bridging_gap);
  out.sensed_events_used(est.sensed_events_used);
  for (int leg = 0; leg < kLegs; ++leg) {
    const auto l = static_cast<std::size_t>(leg);
    const SensedTiming& st = est.sensed_timing[l];
    for (int e = 0; e < kEvents; ++e) {
      const auto k = static_cast<std::size_t>(leg * kEvents + e);
      out.event_phase_offset()[k] = est.event_phase_offset[l][static_cast<std::size_t>(e)];
      // G11 relative to the state's own time, so a receiver needs no clock origin.
      out.sensed_event_age_s()[k] = est.t_s - st.last_s[static_cast<std::size_t>(e)];  // NaN stays NaN
    }
    out.sensed_stride_s()[l] = st.stride_s;
    out.sensed_stride_std_s()[l] = st.stride_std_s;
    for (int e = 0; e < kEvents; ++e) {
      const auto k = static_cast<std::size_t>(leg * kEvents + e);
      out.sensed_forecast_bias_s()[k] = st.forecast_bias_s[static_cast<std::size_t>(e)];
      out.sensed_forecast_sd_s()[k] = st.forecast_sd_s[static_cast<std::size_t>(e)];
      out.sensed_report_age_s()[k] = est.t_s - st.reported_s[static_cast<std::size_t>(e)];  // G16
    }
  }
  std::uint8_t kinds = 0;  // one set of kinds per sensor: both legs carry the same
  for (int e = 0; e < kEvents; ++e)
    if (est.sensed_timing[0].reports[static_cast<std::size_t>(e)]) kinds = static_cast<std::uint8_t>(kinds | (1u << e));
  out.sensed_kinds(kinds);
}

std::optional<Reason> from_msg(const msg::GaitState& m, int modes, GaitEstimate& est,
                               Vector6& angle_rad, std::uint8_t& angle_valid) {
  if (m.subject_id().size() == 0) return Reason::kBadId;
  const int n = state_size(modes);
  if (m.x_star().size() != static_cast<std::size_t>(modes) ||
      m.x_star_std().size() != static_cast<std::size_t>(modes) ||
      m.covariance().size() != static_cast<std::size_t>(n * (n + 1) / 2)) {
    return Reason::kWrongSize;
  }
  if (!finite(m.v_hz()) || !finite(m.s_l()) || !finite(m.s_r()) || !finite(m.phase_offset()) ||
      !all_finite(m.x_star()) || !all_finite(m.covariance()) || !all_finite(m.angle_rad()) ||
      !finite(m.variance_scale()) || !all_finite(m.event_phase_offset())) {
    return Reason::kNonFinite;
  }
  if (static_cast<std::uint32_t>(m.mode()) > static_cast<std::uint32_t>(msg::ESTIMATOR_TRACKING)) {
    return Reason::kMalformed;
  }
  // The predictor divides by v; a state from a foreign writer must not make it produce Inf.
  if (!(m.v_hz() >= kMinStrideHz && m.v_hz() <= kMaxStrideHz) || !(std::fabs(m.s_l()) <= kMaxPhase) ||
      !(std::fabs(m.phase_offset()) <= kMaxPhase) || !all_within(m.x_star(), kMaxLatent) ||
      !all_within(m.covariance(), kMaxCovariance) ||
      !(m.variance_scale() >= 0.0 && m.variance_scale() <= kMaxVarianceScale) ||
      !all_within(m.event_phase_offset(), kMaxEventOffset) || !nan_or_within(m.sensed_event_age_s(), -1.0, kMaxEventAgeS) ||
      !nan_or_within(m.sensed_stride_s(), kMinSensedStrideS, kMaxSensedStrideS) ||
      !nan_or_within(m.sensed_stride_std_s(), 0.0, kMaxSensedStrideS) ||
      !both_or_neither(m.sensed_stride_s(), m.sensed_stride_std_s()) ||
      !nan_or_within(m.sensed_forecast_bias_s(), -kMaxForecastErrorS, kMaxForecastErrorS) ||
      !nan_or_within(m.sensed_forecast_sd_s(), 0.0, kMaxForecastErrorS) ||
      !both_or_neither(m.sensed_forecast_bias_s(), m.sensed_forecast_sd_s()) ||
      !nan_or_within(m.sensed_report_age_s(), -1.0, kMaxEventAgeS) || m.sensed_kinds() >= (1u << kEvents)) {
    return Reason::kImplausible;
  }
  est.x.resize(n);
  est.P.resize(n, n);
  est.x(kIdxV) = m.v_hz();
  est.x(kIdxSl) = m.s_l();
  est.x(kIdxDs) = m.phase_offset();
  for (int i = 0; i < modes; ++i) est.x(kIdxLatent + i) = m.x_star()[static_cast<std::size_t>(i)];
  std::size_t k = 0;
  for (int r = 0; r < n; ++r)
    for (int c = r; c < n; ++c) {
      est.P(r, c) = m.covariance()[k];
      est.P(c, r) = m.covariance()[k];
      ++k;
    }
  est.t_s = 0.0;
  est.mode = from_msg(m.mode());
  est.status = static_cast<SolverStatus>(m.solver_code() >= 0 && m.solver_code() <= 11 ? m.solver_code() : 9);
  est.evaluations = static_cast<int>(m.iterations());
  est.cost = m.cost();
  est.nis = m.nis();
  est.nis_dof = static_cast<int>(m.nis_dof());
  est.nis_window_per_dof = m.nis_window_per_dof();
  est.conforming = m.conforming();
  est.variance_scale = m.variance_scale();
  est.reinitialized = m.reinitialized();
  est.diverged = m.diverged();
  est.after_gap = m.after_gap();
  // G9: the predictor adds the subject's event timing; without it the prediction service's
  // event times would differ from the estimator's.
  est.sensed_events_used = m.sensed_events_used();
  for (int leg = 0; leg < kLegs; ++leg) {
    const auto l = static_cast<std::size_t>(leg);
    for (int e = 0; e < kEvents; ++e) {
      const auto k = static_cast<std::size_t>(leg * kEvents + e);
      est.event_phase_offset[l][static_cast<std::size_t>(e)] = m.event_phase_offset()[k];
      est.sensed_timing[l].last_s[static_cast<std::size_t>(e)] = -m.sensed_event_age_s()[k];  // est.t_s = 0
      est.sensed_timing[l].forecast_bias_s[static_cast<std::size_t>(e)] = m.sensed_forecast_bias_s()[k];  // G13
      est.sensed_timing[l].forecast_sd_s[static_cast<std::size_t>(e)] = m.sensed_forecast_sd_s()[k];
      est.sensed_timing[l].reported_s[static_cast<std::size_t>(e)] = -m.sensed_report_age_s()[k];  // G16
      est.sensed_timing[l].reports[static_cast<std::size_t>(e)] = (m.sensed_kinds() >> e) & 1u;
    }
    est.sensed_timing[l].stride_s = m.sensed_stride_s()[l];
    est.sensed_timing[l].stride_std_s = m.sensed_stride_std_s()[l];
  }
  angle_valid = to_mask(m.angle_valid());
  for (int c = 0; c < kChannels; ++c) angle_rad(c) = m.angle_rad()[static_cast<std::size_t>(c)];
  return std::nullopt;
}

std::optional<Reason> from_msg(const msg::SensedGaitEvent& m, std::int64_t origin_ns, EventObservation& out) {
  if (m.subject_id().size() == 0) return Reason::kBadId;
  const auto leg = static_cast<std::uint32_t>(m.leg());
  const auto event = static_cast<std::uint32_t>(m.event());
  if (leg > static_cast<std::uint32_t>(msg::SENSED_LEG_RIGHT) || event > static_cast<std::uint32_t>(msg::SENSED_EVENT_TO)) {
    return Reason::kEventMalformed;
  }
  std::int64_t since_origin_ns = 0;
  if (__builtin_sub_overflow(m.stamp_ns(), origin_ns, &since_origin_ns)) return Reason::kEventClockMismatch;
  out.t_s = static_cast<double>(since_origin_ns) * 1e-9;
  out.leg = static_cast<Leg>(leg);          // same order: left, right
  out.event = static_cast<GaitEvent>(event);  // same order: IC, FF, HO, TO
  out.confidence = m.confidence();
  return std::nullopt;
}

void to_msg(const std::string& subject_id, const std::string& source_id, std::int64_t stamp_ns, Leg leg,
            GaitEvent event, double confidence, msg::SensedGaitEvent& out) {
  out.subject_id(subject_id);
  out.source_id(source_id);
  out.stamp_ns(stamp_ns);
  out.leg(leg == Leg::Left ? msg::SENSED_LEG_LEFT : msg::SENSED_LEG_RIGHT);
  out.event(static_cast<msg::SensedEventKind>(static_cast<std::uint32_t>(event)));
  out.confidence(confidence);
}

bool usable(const msg::GaitState& m) { return m.locked() || m.bridging_gap(); }

void to_msg(const EventPrediction& events, const GaitEstimate& est, std::int64_t stamp_ns,
            msg::GaitEvents& out) {
  for (int leg = 0; leg < kLegs; ++leg) {
    // The phase counted from the leg's (sensed) IC, as validated (G9): s without sensors.
    const double s = est.phase_from_ic(static_cast<Leg>(leg));
    auto& legmsg = out.legs()[static_cast<std::size_t>(leg)];
    legmsg.phase(s - std::floor(s));
    for (int e = 0; e < kEvents; ++e) {
      const EventTiming& t = events.legs[static_cast<std::size_t>(leg)][static_cast<std::size_t>(e)];
      auto& em = legmsg.events()[static_cast<std::size_t>(e)];
      em.available(t.available);
      em.time_to_next_s(t.available ? t.time_to_s : 0.0);
      em.time_to_next_std_s(t.available ? t.std_s : 0.0);
      em.predicted_stamp_ns(t.available ? stamp_ns + std::llround(t.time_to_s * 1e9) : 0);
    }
  }
}

void clear_events(msg::GaitEvents& out) {
  // Field by field: a default-constructed msg::EventPrediction would register every
  // TypeObject of the IDL (fastddsgen -typeobject), which is slow on a hot path.
  for (auto& leg : out.legs()) {
    leg.phase(0.0);
    for (auto& e : leg.events()) {
      e.available(false);
      e.time_to_next_s(0.0);
      e.time_to_next_std_s(0.0);
      e.predicted_stamp_ns(0);
    }
  }
}

void to_msg(const HorizonPrediction& p, std::uint32_t mask, std::int64_t state_stamp_ns,
            std::uint8_t angle_valid, msg::HorizonPrediction& out) {
  out.horizon_s(p.horizon_s);
  out.target_stamp_ns(state_stamp_ns + std::llround(p.horizon_s * 1e9));
  for (int c = 0; c < kChannels; ++c) {
    const auto i = static_cast<std::size_t>(c);
    const JointPrediction& j = p.channel[i];
    const bool angle = (mask & msg::SIGNAL_ANGLE) && ((angle_valid >> c) & 1u);
    out.angle_rad()[i] = angle ? j.angle.value : 0.0;
    out.angle_std_rad()[i] = angle ? j.angle.std : 0.0;
    const bool vel = mask & msg::SIGNAL_VELOCITY;
    out.velocity_rad_s()[i] = vel ? j.velocity.value : 0.0;
    out.velocity_std_rad_s()[i] = vel ? j.velocity.std : 0.0;
    const bool acc = mask & msg::SIGNAL_ACCELERATION;
    out.acceleration_rad_s2()[i] = acc ? j.acceleration.value : 0.0;
    out.acceleration_std_rad_s2()[i] = acc ? j.acceleration.std : 0.0;
    const bool jerk = mask & msg::SIGNAL_JERK;
    out.jerk_rad_s3()[i] = jerk ? j.jerk.value : 0.0;
    out.jerk_std_rad_s3()[i] = jerk ? j.jerk.std : 0.0;
  }
}

}  // namespace gaitcast::svc

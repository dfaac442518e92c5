#include "data/preprocess.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <string>

#include "data/text_table.hpp"

namespace gaitcast {

namespace {


using detail::num;

/// One second-order section in transposed direct form II:
/// y = b0 x + s1;  s1' = b1 x - a1 y + s2;  s2' = b2 x - a2 y.
struct Section {
  double b0 = 0, b1 = 0, b2 = 0, a1 = 0, a2 = 0;
};

/// Digital Butterworth low-pass as sections, unity gain at DC. Bilinear transform
/// s = 2 fs (z - 1) / (z + 1) with the analog cutoff prewarped to wa = 2 fs tan(pi fc / fs), so the
/// digital -3 dB frequency is exactly fc; the N zeros land at z = -1 (Nyquist).
std::vector<Section> butterworth_lowpass(int order, double cutoff_hz, double rate_hz) {
  const double k = 2.0 * rate_hz;
  const double wa = k * std::tan(kPi * cutoff_hz / rate_hz);
  std::vector<Section> sections;
  for (int i = 0; i < order / 2; ++i) {
    // Left-half-plane analog pole of the conjugate pair i.
    const double theta = kPi * (2.0 * i + 1.0 + order) / (2.0 * order);
    const std::complex<double> p = wa * std::complex<double>(std::cos(theta), std::sin(theta));
    const std::complex<double> z = (k + p) / (k - p);
    Section s;
    s.a1 = -2.0 * z.real();
    s.a2 = std::norm(z);
    const double g = (1.0 + s.a1 + s.a2) / 4.0;  // numerator g (1 + z^-1)^2, DC gain 1
    s.b0 = g;
    s.b1 = 2.0 * g;
    s.b2 = g;
    sections.push_back(s);
  }
  if (order % 2 == 1) {
    const double z = (k - wa) / (k + wa);  // real analog pole at -wa
    Section s;
    s.a1 = -z;
    const double g = (1.0 + s.a1) / 2.0;
    s.b0 = g;
    s.b1 = g;
    sections.push_back(s);
  }
  return sections;
}

/// Runs the cascade over `x` in place, starting each section in its steady state for a constant
/// input equal to x[0] (every section has unity DC gain, so each sees x[0] at rest).
void run_cascade(const std::vector<Section>& sections, std::vector<double>& x) {
  if (x.empty()) return;
  for (const Section& s : sections) {
    const double u = x.front();
    double s1 = (s.b1 + s.b2 - s.a1 - s.a2) * u;
    double s2 = (s.b2 - s.a2) * u;
    for (double& v : x) {
      const double in = v;
      const double y = s.b0 * in + s1;
      s1 = s.b1 * in - s.a1 * y + s2;
      s2 = s.b2 * in - s.a2 * y;
      v = y;
    }
  }
}

void check_rate(double rate_hz, const char* fn) {
  if (!std::isfinite(rate_hz) || rate_hz <= 0.0) {
    throw std::invalid_argument(std::string(fn) + ": rate_hz = " + num(rate_hz) + " must be finite and > 0");
  }
}

void check_finite(const Eigen::MatrixXd& x, const char* fn) {
  if (x.allFinite()) return;
  for (Eigen::Index c = 0; c < x.cols(); ++c) {
    for (Eigen::Index r = 0; r < x.rows(); ++r) {
      if (!std::isfinite(x(r, c))) {
        throw std::invalid_argument(std::string(fn) + ": non-finite sample at row " + std::to_string(r) +
                                    ", column " + std::to_string(c));
      }
    }
  }
}

}  // namespace

Eigen::MatrixXd zero_lag_lowpass(const Eigen::MatrixXd& x, double rate_hz, const FilterConfig& cfg) {
  check_rate(rate_hz, "zero_lag_lowpass");
  if (cfg.order < 1 || cfg.order > 4) {
    throw std::invalid_argument("FilterConfig.order = " + std::to_string(cfg.order) + ": must be 1..4");
  }
  if (!std::isfinite(cfg.cutoff_hz) || cfg.cutoff_hz <= 0.0 || cfg.cutoff_hz >= 0.5 * rate_hz) {
    throw std::invalid_argument("FilterConfig.cutoff_hz = " + num(cfg.cutoff_hz) + ": must be in (0, " +
                                num(0.5 * rate_hz) + ") Hz for rate " + num(rate_hz) + " Hz");
  }
  const Eigen::Index n = x.rows();
  const Eigen::Index min_pad = 3 * (cfg.order + 1);
  if (n <= min_pad) {
    throw std::invalid_argument("zero_lag_lowpass: " + std::to_string(n) + " samples, need at least " +
                                std::to_string(min_pad + 1) + " for order " + std::to_string(cfg.order));
  }
  check_finite(x, "zero_lag_lowpass");

  const auto sections = butterworth_lowpass(cfg.order, cfg.cutoff_hz, rate_hz);
  // Three cutoff periods let the start-up transient (the padded edge is not really constant)
  // decay to ~1e-6 for order 2; scipy's 3 (order + 1) alone leaves ~1e-2 at 6 Hz / 100 Hz.
  const auto periods = static_cast<Eigen::Index>(std::ceil(3.0 * rate_hz / cfg.cutoff_hz));
  const Eigen::Index pad = std::min(n - 1, std::max(min_pad, periods));

  Eigen::MatrixXd y(n, x.cols());
  std::vector<double> buf(static_cast<std::size_t>(n + 2 * pad));
  for (Eigen::Index c = 0; c < x.cols(); ++c) {
    const double first = x(0, c);
    const double last = x(n - 1, c);
    // Odd reflection about the end points: [2 x0 - x(pad..1), x, 2 x(n-1) - x(n-2..n-1-pad)].
    for (Eigen::Index i = 0; i < pad; ++i) buf[static_cast<std::size_t>(i)] = 2.0 * first - x(pad - i, c);
    for (Eigen::Index i = 0; i < n; ++i) buf[static_cast<std::size_t>(pad + i)] = x(i, c);
    for (Eigen::Index i = 0; i < pad; ++i) buf[static_cast<std::size_t>(pad + n + i)] = 2.0 * last - x(n - 2 - i, c);
    run_cascade(sections, buf);
    std::reverse(buf.begin(), buf.end());
    run_cascade(sections, buf);
    std::reverse(buf.begin(), buf.end());
    for (Eigen::Index i = 0; i < n; ++i) y(i, c) = buf[static_cast<std::size_t>(pad + i)];
  }
  return y;
}

Eigen::MatrixXd differentiate(const Eigen::MatrixXd& x, double rate_hz) {
  check_rate(rate_hz, "differentiate");
  const Eigen::Index n = x.rows();
  if (n < 2) throw std::invalid_argument("differentiate: " + std::to_string(n) + " samples, need at least 2");
  Eigen::MatrixXd d(n, x.cols());
  d.row(0) = (x.row(1) - x.row(0)) * rate_hz;
  d.row(n - 1) = (x.row(n - 1) - x.row(n - 2)) * rate_hz;
  if (n > 2) d.middleRows(1, n - 2) = (x.bottomRows(n - 2) - x.topRows(n - 2)) * (0.5 * rate_hz);
  return d;
}

Kinematics compute_kinematics(const Trial& trial, const FilterConfig& cfg) {
  if (trial.angles_rad.rows() != trial.time_s.size()) {
    throw std::invalid_argument("compute_kinematics: trial '" + trial.trial_name + "' has " +
                                std::to_string(trial.time_s.size()) + " times and " +
                                std::to_string(trial.angles_rad.rows()) + " angle rows");
  }
  Kinematics k;
  const Eigen::MatrixXd angle = zero_lag_lowpass(trial.angles_rad, trial.rate_hz, cfg);
  const Eigen::MatrixXd vel = differentiate(angle, trial.rate_hz);
  const Eigen::MatrixXd acc = differentiate(vel, trial.rate_hz);
  k.jerk = differentiate(acc, trial.rate_hz);
  k.angle_rad = angle;
  k.velocity = vel;
  k.acceleration = acc;
  return k;
}

void SegmentationReport::merge(const SegmentationReport& other) {
  candidates += other.candidates;
  used += other.used;
  for (const auto& [reason, count] : other.rejected) rejected[reason] += count;
}

int SegmentationReport::rejected_total() const {
  int total = 0;
  for (const auto& entry : rejected) total += entry.second;
  return total;
}

std::vector<Stride> segment_strides(const Trial& trial, std::size_t trial_index, const StrideConfig& cfg,
                                    SegmentationReport& report) {
  if (!std::isfinite(cfg.min_stride_s) || !std::isfinite(cfg.max_stride_s) || cfg.min_stride_s <= 0.0 ||
      cfg.min_stride_s >= cfg.max_stride_s) {
    throw std::invalid_argument("StrideConfig: min_stride_s = " + num(cfg.min_stride_s) + ", max_stride_s = " +
                                num(cfg.max_stride_s) + ": need 0 < min_stride_s < max_stride_s");
  }
  std::vector<Stride> strides;
  for (const Leg leg : kAllLegs) {
    std::vector<double> ics;
    bool kind_in_trial[kEvents] = {false, false, false, false};
    for (const auto& ev : trial.events) {
      if (ev.leg != leg) continue;
      kind_in_trial[static_cast<int>(ev.event)] = true;
      if (ev.event == GaitEvent::IC) ics.push_back(ev.time_s);
    }
    std::sort(ics.begin(), ics.end());  // Trial guarantees it; cheap insurance for hand-built trials
    for (std::size_t i = 0; i + 1 < ics.size(); ++i) {
      ++report.candidates;
      Stride st;
      st.trial_index = trial_index;
      st.leg = leg;
      st.t_start_s = ics[i];
      st.t_end_s = ics[i + 1];
      const double T = st.stride_time_s();
      if (T < cfg.min_stride_s || T > cfg.max_stride_s) {
        ++report.rejected[kRejectStrideTime];
        continue;
      }
      int count[kEvents] = {0, 0, 0, 0};
      double when[kEvents] = {0, 0, 0, 0};
      for (const auto& ev : trial.events) {
        if (ev.leg != leg || ev.event == GaitEvent::IC) continue;
        if (ev.time_s < st.t_start_s || ev.time_s >= st.t_end_s) continue;
        const int k = static_cast<int>(ev.event);
        ++count[k];
        when[k] = ev.time_s;
      }
      const char* reason = nullptr;
      for (const GaitEvent e : kModelledEvents) {
        if (count[static_cast<int>(e)] > 1) reason = kRejectDuplicateEvent;
      }
      if (!reason) {
        // Present events must be strictly increasing in FF, HO, TO order.
        double prev = -std::numeric_limits<double>::infinity();
        for (const GaitEvent e : kModelledEvents) {
          const int k = static_cast<int>(e);
          if (count[k] == 0) continue;
          if (!(when[k] > prev)) reason = kRejectEventOrder;
          prev = when[k];
        }
      }
      if (!reason && cfg.reject_missing_events) {
        for (const GaitEvent e : kModelledEvents) {
          const int k = static_cast<int>(e);
          if (kind_in_trial[k] && count[k] == 0) reason = kRejectMissingEvent;
        }
      }
      if (reason) {
        ++report.rejected[reason];
        continue;
      }
      const auto normalized = [&](GaitEvent e) -> std::optional<double> {
        const int k = static_cast<int>(e);
        if (count[k] == 0) return std::nullopt;
        return (when[k] - st.t_start_s) / T;
      };
      st.s_ff = normalized(GaitEvent::FF);
      st.s_ho = normalized(GaitEvent::HO);
      st.s_to = normalized(GaitEvent::TO);
      ++report.used;
      strides.push_back(st);
    }
  }
  return strides;
}

}  // namespace gaitcast

// Time alignment of the demo logger's stamps with the replayed trial (G60).
#include <algorithm>
#include <cmath>
#include <vector>

#include "demo_summary.hpp"

namespace gaitcast::demo {

double bridge_angle_rad(const TrialResampler& trial, double t, int channel, double step) {
  const double pos = t / step;
  const double k = std::floor(pos);
  const double f = pos - k;
  return (1 - f) * trial.angle_rad(k * step, channel) + f * trial.angle_rad((k + 1) * step, channel);
}

namespace {

struct AngleRow {
  std::int64_t stamp_ns = 0;
  std::array<double, 6> angle_rad{};
};

std::vector<AngleRow> angle_rows(const CsvTable& t, const std::vector<std::size_t>& rows) {
  const std::size_t stamp = t.column("stamp_ns");
  std::array<std::size_t, 6> angle{};
  for (int c = 0; c < 6; ++c) angle[static_cast<std::size_t>(c)] = t.column("angle" + std::to_string(c));
  std::vector<AngleRow> out;
  for (std::size_t r : rows) {
    AngleRow a;
    a.stamp_ns = t.integer(r, stamp);
    for (std::size_t c = 0; c < 6; ++c) a.angle_rad[c] = t.number(r, angle[c]);
    out.push_back(a);
  }
  return out;
}

/// Squared angle errors, deg^2, of `rows` against the bridge's replica under `axis`; rows
/// mapped outside a non-looped trial are left out.
template <class Visit>
void for_each_error(const TrialResampler& trial, const TimeAxis& axis, const std::vector<AngleRow>& rows, Visit visit) {
  const double step = axis.speed / axis.rate_hz;
  for (const AngleRow& r : rows) {
    const double t = axis.trial_time(r.stamp_ns);
    const double tw = trial.wrap(t);
    if (!trial.loop() && !(tw >= 0.0 && tw <= trial.last_s())) continue;
    for (int c = 0; c < 6; ++c) {
      visit(kRadToDeg * r.angle_rad[static_cast<std::size_t>(c)] - kRadToDeg * bridge_angle_rad(trial, t, c, step));
    }
  }
}

/// The filter delay, ns, that makes the GaitState angles match the bridge's replica best:
/// a 1 ms grid over 0..100 ms, then refined to 10 ns.
std::int64_t fit_delay_ns(const TrialResampler& trial, TimeAxis axis, const std::vector<AngleRow>& sample) {
  auto misfit = [&](std::int64_t d) {
    axis.delay_ns = d;
    double e = 0.0;
    for_each_error(trial, axis, sample, [&](double err) { e += err * err; });
    return e;
  };
  auto best_of = [&](std::int64_t from, std::int64_t to, std::int64_t grid) {
    std::int64_t best = from;
    double best_e = misfit(from);
    for (std::int64_t d = from + grid; d <= to; d += grid) {
      const double e = misfit(d);
      if (e < best_e) best = d, best_e = e;  // first minimum on ties
    }
    return best;
  };
  std::int64_t best = best_of(0, 100'000'000, 1'000'000);
  for (const auto& [span, grid] : {std::pair<std::int64_t, std::int64_t>{1'000'000, 20'000}, {20'000, 400}, {400, 10}}) {
    best = std::max<std::int64_t>(0, best_of(best - span, best + span, grid));
  }
  return best;
}

}  // namespace

Alignment align(const TrialResampler& trial, const DemoLogs& logs, const SummaryOptions& o) {
  Alignment a;
  a.axis.rate_hz = o.rate_hz;
  a.axis.speed = o.speed;
  std::vector<AngleRow> check;
  if (!logs.joints.empty()) {
    const CsvTable& j = logs.joints;
    a.from_joints = true;
    a.axis.seq0 = j.integer(0, j.column("seq"));
    a.axis.stamp0 = j.integer(0, j.column("stamp_ns"));
    a.axis.delay_ns = j.integer(0, j.column("source_delay_ns"));
    std::vector<std::size_t> all(j.rows());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    check = angle_rows(j, all);
  } else {
    // No joint_state log (the secure profile's controller may not read it): a GaitState
    // carries its JointState's seq, stamp and angles, so only the filter delay is unknown.
    const CsvTable& s = logs.states;
    const std::size_t locked = s.column("locked");
    std::vector<std::size_t> fit;
    for (std::size_t r = 0; r < s.rows(); ++r)
      if (s.text(r, locked) == "1") fit.push_back(r);
    if (fit.empty()) throw DemoInputError("neither joints.csv nor locked gait_state samples to align the time axes");
    a.axis.seq0 = s.integer(fit[0], s.column("joint_seq"));
    a.axis.stamp0 = s.integer(fit[0], s.column("stamp_ns"));
    check = angle_rows(s, fit);
    std::vector<AngleRow> sample;
    const std::size_t stride = std::max<std::size_t>(1, check.size() / 40);
    for (std::size_t i = 0; i < check.size(); i += stride) sample.push_back(check[i]);
    a.axis.delay_ns = fit_delay_ns(trial, a.axis, sample);
  }
  double sq = 0.0;
  std::size_t n = 0;
  for_each_error(trial, a.axis, check, [&](double err) {
    sq += err * err;
    ++n;
    a.max_deg = std::max(a.max_deg, std::abs(err));
  });
  a.rms_deg = n > 0 ? std::sqrt(sq / static_cast<double>(n)) : std::nan("");
  return a;
}

}  // namespace gaitcast::demo

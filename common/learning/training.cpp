#include "learning/training.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include "data/sha256.hpp"
#include "learning/ppca.hpp"

namespace gaitcast {
namespace {

/// Linear interpolation of column `ch` of a uniformly sampled signal at time t.
double sample_at(const Eigen::VectorXd& time, const ChannelMatrix& x, int ch, double t) {
  const Eigen::Index n = time.size();
  const double dt = (time(n - 1) - time(0)) / static_cast<double>(n - 1);
  double u = (t - time(0)) / dt;
  u = std::clamp(u, 0.0, static_cast<double>(n - 1));
  const Eigen::Index i = std::min<Eigen::Index>(static_cast<Eigen::Index>(u), n - 2);
  const double a = u - static_cast<double>(i);
  return (1.0 - a) * x(i, ch) + a * x(i + 1, ch);
}

}  // namespace

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

namespace {

/// s_l - s_r observed at each right IC inside a left stride: (t_R - t_L) / T_L (mod 1).
void phase_offsets(const Trial& trial, const std::vector<Stride>& strides, std::vector<double>& out) {
  for (const Stride& st : strides) {
    if (st.leg != Leg::Left) continue;
    for (const EventMark& e : trial.events) {
      if (e.leg == Leg::Right && e.event == GaitEvent::IC && e.time_s > st.t_start_s && e.time_s < st.t_end_s) {
        out.push_back((e.time_s - st.t_start_s) / st.stride_time_s());
      }
    }
  }
}

}  // namespace

void validate(const TrainingConfig& cfg) {
  auto bad = [](const std::string& key, const std::string& value, const std::string& range) {
    throw std::invalid_argument("training config: " + key + " = " + value + " is invalid (allowed: " + range + ")");
  };
  if (cfg.points < 8 || cfg.points > 1000) bad("points", std::to_string(cfg.points), "8..1000");
  if (cfg.modes < 0 || cfg.modes > 64) bad("modes", std::to_string(cfg.modes), "0..64");
  if (cfg.modes >= 3 * cfg.points + 3) bad("modes", std::to_string(cfg.modes), "< 3*points+3");
  const int kmax = std::min(kMaxHarmonics, (cfg.points - 1) / 2);
  if (cfg.harmonics < 0 || cfg.harmonics > kmax) bad("harmonics", std::to_string(cfg.harmonics), "0 (auto) or 1.." + std::to_string(kmax));
  if (!(cfg.harmonic_threshold > 0 && cfg.harmonic_threshold < 1)) bad("harmonic_threshold", std::to_string(cfg.harmonic_threshold), "(0, 1)");
  for (double w : cfg.event_weight)
    if (!(w > 0 && std::isfinite(w))) bad("event_weight", std::to_string(w), "> 0");
  if (!(cfg.strides.min_stride_s > 0 && cfg.strides.min_stride_s < cfg.strides.max_stride_s)) {
    bad("strides.min_stride_s/max_stride_s", std::to_string(cfg.strides.min_stride_s) + "/" + std::to_string(cfg.strides.max_stride_s), "0 < min < max");
  }
}

TrainingConfig training_config_of(const GaitModel& model) {
  TrainingConfig cfg;
  const ModelHyperparameters& h = model.hyperparameters();
  cfg.points = h.points;
  cfg.modes = h.modes;
  cfg.harmonics = h.harmonics;
  cfg.event_weight = h.event_weight;
  // Older or hand-made files may lack the filter: then the defaults training uses.
  const ModelProvenance& pv = model.provenance();
  if (pv.filter_cutoff_hz > 0.0) cfg.filter.cutoff_hz = pv.filter_cutoff_hz;
  if (pv.filter_order > 0) cfg.filter.order = pv.filter_order;
  return cfg;
}

std::string TrainingReport::summary() const {
  std::ostringstream o;
  o << "trials " << trials << ", subjects " << subjects << ", strides used " << (strides_left + strides_right)
    << " (L " << strides_left << ", R " << strides_right << ") of " << segmentation.candidates << " candidates";
  for (const auto& [reason, n] : segmentation.rejected) o << "\n  rejected " << n << ": " << reason;
  for (const auto& [trial, why] : trials_rejected) o << "\n  trial " << trial << " not used: " << why;
  o << "\n  strides without FF " << missing_ff << ", HO " << missing_ho << ", TO " << missing_to;
  o << "\n  PPCA " << (used_em ? "EM with missing entries" : "closed form");
  if (used_em) o << " (" << em_iterations << " iterations" << (em_converged ? "" : ", NOT converged") << ")";
  o << "\n  Fourier harmonics " << harmonics << ", fit residual " << fourier_fit_rel_rms * 100.0 << " % RMS";
  return o.str();
}

StrideMatrix build_stride_matrix(const Dataset& data, const TrainingConfig& cfg, TrainingReport& report,
                                 const ProgressFn& progress) {
  const int d = cfg.points;
  StrideMatrix out;
  std::vector<Eigen::VectorXd> rows;
  report.trials = static_cast<int>(data.trials.size());
  report.subjects = static_cast<int>(data.subjects().size());
  for (std::size_t ti = 0; ti < data.trials.size(); ++ti) {
    const Trial& trial = data.trials[ti];
    if (progress && (ti % 10 == 0 || ti + 1 == data.trials.size())) {
      progress("stride vectors: trial " + std::to_string(ti + 1) + "/" + std::to_string(data.trials.size()));
    }
    SegmentationReport seg;
    const std::vector<Stride> strides = segment_strides(trial, ti, cfg.strides, seg);
    if (strides.empty()) {
      report.segmentation.merge(seg);
      continue;
    }
    Kinematics kin;
    try {
      kin = compute_kinematics(trial, cfg.filter);
    } catch (const std::invalid_argument& e) {
      // e.g. a rate below twice the cutoff: reject this trial, with its reason, not the dataset.
      report.trials_rejected[trial.trial_name] = e.what();
      seg.rejected["trial cannot be filtered"] += seg.used;
      seg.used = 0;
      report.segmentation.merge(seg);
      continue;
    }
    report.segmentation.merge(seg);
    for (const Stride& st : strides) {
      const double T = st.stride_time_s();
      Eigen::VectorXd y(3 * d + 3);
      for (Joint j : kAllJoints) {
        const int ch = channel(st.leg, j);
        for (int i = 0; i < d; ++i) {
          const double s = static_cast<double>(i) / (d - 1);
          // eq. (1): normalized velocity q~ = T * qdot, sampled at s_i = t/T (eq. 3).
          y(static_cast<int>(j) * d + i) = T * sample_at(trial.time_s, kin.velocity, ch, st.t_start_s + s * T);
        }
      }
      const std::optional<double> ev[kModelEvents] = {st.s_ff, st.s_ho, st.s_to};
      for (int e = 0; e < kModelEvents; ++e) {
        // eq. (4)-(5): W_s weights the event entries.
        y(3 * d + e) = ev[e] ? cfg.event_weight[static_cast<std::size_t>(e)] * *ev[e]
                             : std::numeric_limits<double>::quiet_NaN();
      }
      report.missing_ff += st.s_ff ? 0 : 1;
      report.missing_ho += st.s_ho ? 0 : 1;
      report.missing_to += st.s_to ? 0 : 1;
      (st.leg == Leg::Left ? report.strides_left : report.strides_right) += 1;
      rows.push_back(std::move(y));
      out.strides.push_back(st);
    }
  }
  out.Y.resize(static_cast<Eigen::Index>(rows.size()), 3 * d + 3);
  for (std::size_t i = 0; i < rows.size(); ++i) out.Y.row(static_cast<Eigen::Index>(i)) = rows[i].transpose();
  return out;
}

GaitModel train_model(const Dataset& data, const TrainingConfig& cfg, TrainingReport* report_out,
                      const ProgressFn& progress) {
  validate(cfg);
  TrainingReport report;
  const int d = cfg.points, m = cfg.modes;
  StrideMatrix sm = build_stride_matrix(data, cfg, report, progress);
  const Eigen::Index n = sm.Y.rows();
  if (n < m + 2 || n < 3) {
    throw std::runtime_error("training needs at least max(3, modes + 2) = " + std::to_string(std::max(3, m + 2)) +
                             " usable strides, found " + std::to_string(n));
  }

  // Events observed in fewer than 2 strides cannot be modelled: drop their columns and mark
  // them unavailable rather than inventing a timing.
  std::array<bool, kModelEvents> available{};
  std::vector<Eigen::Index> keep;
  for (Eigen::Index c = 0; c < 3 * d; ++c) keep.push_back(c);
  for (int e = 0; e < kModelEvents; ++e) {
    const Eigen::Index c = 3 * d + e;
    const auto observed = (sm.Y.col(c).array() == sm.Y.col(c).array()).count();  // not NaN
    available[static_cast<std::size_t>(e)] = observed >= 2;
    if (available[static_cast<std::size_t>(e)]) keep.push_back(c);
  }
  Eigen::MatrixXd Yk(n, static_cast<Eigen::Index>(keep.size()));
  for (std::size_t k = 0; k < keep.size(); ++k) Yk.col(static_cast<Eigen::Index>(k)) = sm.Y.col(keep[k]);
  if (m >= Yk.cols()) throw std::runtime_error("modes must be below the stride-vector size");

  if (progress) progress("PPCA: " + std::to_string(n) + " strides x " + std::to_string(Yk.cols()) + " dimensions, m = " + std::to_string(m));
  const bool missing = !Yk.allFinite();
  const PpcaResult pp = missing ? ppca_em(Yk, m) : ppca_closed_form(Yk, m);
  report.used_em = missing;
  report.em_iterations = pp.iterations;
  report.em_converged = pp.converged;

  // Back to full-size weighted H_s,w, b_s,w, then unweight the event rows (eq. 7).
  Eigen::MatrixXd Hs = Eigen::MatrixXd::Zero(3 * d + 3, m);
  Eigen::VectorXd bs = Eigen::VectorXd::Zero(3 * d + 3);
  // m = 0 (the mean-only model): H has no columns and no storage, and Eigen's row() of such a
  // matrix offsets a null pointer (undefined behaviour, found by UBSan): copy rows only when m > 0.
  for (std::size_t k = 0; k < keep.size(); ++k) {
    if (m > 0) Hs.row(keep[k]) = pp.H.row(static_cast<Eigen::Index>(k));
    bs(keep[k]) = pp.mean(static_cast<Eigen::Index>(k));
  }
  Eigen::MatrixXd event_H(kModelEvents, m);
  Eigen::Vector3d event_b;
  for (int e = 0; e < kModelEvents; ++e) {
    const double w = cfg.event_weight[static_cast<std::size_t>(e)];
    if (m > 0) event_H.row(e) = Hs.row(3 * d + e) / w;
    event_b(e) = bs(3 * d + e) / w;
  }

  // Fourier fit (eq. 11) of [H_j | b_j] per joint; choose K from the data unless given.
  Eigen::VectorXd s(d);
  for (int i = 0; i < d; ++i) s(i) = static_cast<double>(i) / (d - 1);
  std::array<Eigen::MatrixXd, kJointsPerLeg> targets;
  double energy = 0.0;
  for (int j = 0; j < kJointsPerLeg; ++j) {
    targets[static_cast<std::size_t>(j)].resize(d, m + 1);
    targets[static_cast<std::size_t>(j)] << Hs.middleRows(j * d, d), bs.segment(j * d, d);
    energy += targets[static_cast<std::size_t>(j)].squaredNorm();
  }
  const int kmax = std::min(kMaxHarmonics, (d - 1) / 2);
  const int k_first = cfg.harmonics > 0 ? cfg.harmonics : 1;
  const int k_last = cfg.harmonics > 0 ? cfg.harmonics : kmax;
  int K = k_first;
  Eigen::MatrixXd C;
  double rel = 0.0;
  for (int k = k_first; k <= k_last; ++k) {
    C.resize(2 * k, kJointsPerLeg * (m + 1));
    double resid = 0.0;
    const FourierBasis basis(k);
    for (int j = 0; j < kJointsPerLeg; ++j) {
      const Eigen::MatrixXd cj = fit_fourier(s, targets[static_cast<std::size_t>(j)], k);
      C.middleCols(j * (m + 1), m + 1) = cj;
      for (int i = 0; i < d; ++i) {
        Eigen::RowVectorXd phi(2 * k);
        basis.eval(s(i), 0, phi.data());
        resid += (phi * cj - targets[static_cast<std::size_t>(j)].row(i)).squaredNorm();
      }
    }
    rel = energy > 0 ? std::sqrt(resid / energy) : 0.0;
    K = k;
    if (cfg.harmonics == 0 && rel <= cfg.harmonic_threshold) break;
  }
  report.harmonics = K;
  report.fourier_fit_rel_rms = rel;

  // Statistics that bound extrapolation, and provenance.
  ModelTrainingStats stats;
  double tmin = 1e9, tmax = 0, tsum = 0;
  for (const Stride& st : sm.strides) {
    tmin = std::min(tmin, st.stride_time_s());
    tmax = std::max(tmax, st.stride_time_s());
    tsum += st.stride_time_s();
  }
  stats.stride_time_min_s = tmin;
  stats.stride_time_max_s = tmax;
  stats.stride_time_mean_s = tsum / static_cast<double>(n);
  std::vector<double> offsets;
  std::set<std::size_t> used_trials;
  for (const Stride& st : sm.strides) used_trials.insert(st.trial_index);
  for (std::size_t ti : used_trials) {
    std::vector<Stride> of_trial;
    for (const Stride& st : sm.strides)
      if (st.trial_index == ti) of_trial.push_back(st);
    phase_offsets(data.trials[ti], of_trial, offsets);
  }
  if (!offsets.empty()) {
    stats.phase_offset_min = *std::min_element(offsets.begin(), offsets.end());
    stats.phase_offset_max = *std::max_element(offsets.begin(), offsets.end());
    double sum = 0;
    for (double o : offsets) sum += o;
    stats.phase_offset_mean = sum / static_cast<double>(offsets.size());
  }
  stats.latent_min = m > 0 ? Eigen::VectorXd(pp.scores.colwise().minCoeff().transpose()) : Eigen::VectorXd(0);
  stats.latent_max = m > 0 ? Eigen::VectorXd(pp.scores.colwise().maxCoeff().transpose()) : Eigen::VectorXd(0);
  stats.explained_variance = pp.explained_variance;
  stats.fourier_fit_rel_rms = rel;
  stats.total_variance = pp.H.squaredNorm() + static_cast<double>(Yk.cols()) * pp.sigma2;

  ModelProvenance pv;
  std::map<std::size_t, int> strides_per_trial;
  for (const Stride& st : sm.strides) strides_per_trial[st.trial_index] += 1;
  for (std::size_t ti = 0; ti < data.trials.size(); ++ti) {
    const Trial& t = data.trials[ti];
    const int ns = strides_per_trial.count(ti) ? strides_per_trial[ti] : 0;
    pv.files.push_back({t.path, t.path.empty() ? "" : sha256_file(t.path), ns});
    if (!t.events_path.empty()) pv.files.push_back({t.events_path, sha256_file(t.events_path), 0});
  }
  for (const auto& e : data.report.entries)
    if (!e.used && !e.companion) pv.files_rejected[e.path] = 1;
  pv.subjects = report.subjects;
  pv.strides_used = static_cast<int>(n);
  pv.strides_missing_ff = report.missing_ff;
  pv.strides_missing_ho = report.missing_ho;
  pv.strides_missing_to = report.missing_to;
  pv.strides_rejected = report.segmentation.rejected;
  pv.solver = missing ? "em-missing" : "closed-form";
  pv.created_utc = utc_now();
  pv.tool_version = "gaitcast 0.1.0";
  pv.filter_cutoff_hz = cfg.filter.cutoff_hz;
  pv.filter_order = cfg.filter.order;

  ModelHyperparameters h;
  h.points = d;
  h.modes = m;
  h.harmonics = K;
  h.event_weight = cfg.event_weight;
  if (report_out) *report_out = report;
  return GaitModel(h, C, event_H, event_b, available, pp.sigma2, stats, pv);
}

}  // namespace gaitcast

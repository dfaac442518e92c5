#include "learning/adaptation.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <ctime>
#include <set>
#include <sstream>

#include "data/sha256.hpp"
#include "model/model_io.hpp"

namespace gaitcast {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// G41: a joint whose mean correlates this much better with another joint of the model than
/// with its own is taken for swapped columns.
constexpr double kSwapMargin = 0.3;

/// The model in stride-vector space (eq. 3-7): weighted H (D x m) and b (D), D = 3d + 3,
/// the joint rows evaluated from the Fourier series (eq. 12) at s_i = (i-1)/(d-1).
struct StrideSpace {
  Eigen::MatrixXd H;
  Eigen::VectorXd b;
};

StrideSpace stride_space(const GaitModel& model) {
  const ModelHyperparameters& h = model.hyperparameters();
  const int d = h.points, m = h.modes;
  StrideSpace sp{Eigen::MatrixXd::Zero(3 * d + 3, m), Eigen::VectorXd::Zero(3 * d + 3)};
  Eigen::RowVectorXd row(kJointsPerLeg * (m + 1));
  for (int i = 0; i < d; ++i) {
    model.joint_rows(static_cast<double>(i) / (d - 1), 0, row.data());
    for (int j = 0; j < kJointsPerLeg; ++j) {
      if (m > 0) sp.H.row(j * d + i) = row.segment(j * (m + 1), m);
      sp.b(j * d + i) = row(j * (m + 1) + m);
    }
  }
  for (int e = 0; e < kModelEvents; ++e) {
    const double w = h.event_weight[static_cast<std::size_t>(e)];
    if (m > 0) sp.H.row(3 * d + e) = w * model.event_modes().row(e);
    sp.b(3 * d + e) = w * model.event_mean()(e);
  }
  return sp;
}

/// E-step of PPCA (eq. 6) on the observed (finite) entries of one stride: posterior mean of
/// x* and the expected squared residual E||y_o - b_o - H_o x*||^2 (eq. G40c).
struct Posterior {
  Eigen::VectorXd mean;   ///< E[x* | y_o]
  Eigen::VectorXd completed;  ///< y with missing entries replaced by H E[x*] + b
  double expected_sq_residual = 0.0;
  int observed = 0;
};

Posterior posterior(const Eigen::VectorXd& y, const StrideSpace& sp, double sigma2) {
  const Eigen::Index D = y.size(), m = sp.H.cols();
  std::vector<Eigen::Index> obs;
  for (Eigen::Index i = 0; i < D; ++i)
    if (std::isfinite(y(i))) obs.push_back(i);
  Posterior p;
  p.observed = static_cast<int>(obs.size());
  p.mean = Eigen::VectorXd::Zero(m);
  Eigen::VectorXd r(static_cast<Eigen::Index>(obs.size()));
  for (std::size_t k = 0; k < obs.size(); ++k) r(static_cast<Eigen::Index>(k)) = y(obs[k]) - sp.b(obs[k]);
  double trace = 0.0;
  if (m > 0) {
    Eigen::MatrixXd Ho(static_cast<Eigen::Index>(obs.size()), m);
    for (std::size_t k = 0; k < obs.size(); ++k) Ho.row(static_cast<Eigen::Index>(k)) = sp.H.row(obs[k]);
    const Eigen::MatrixXd M = Ho.transpose() * Ho + sigma2 * Eigen::MatrixXd::Identity(m, m);
    const Eigen::LLT<Eigen::MatrixXd> llt(M);
    p.mean = llt.solve(Ho.transpose() * r);
    r -= Ho * p.mean;
    // tr(H_o Cov H_o^T) with Cov = sigma^2 M^-1.
    trace = sigma2 * (llt.solve(Ho.transpose() * Ho)).trace();
  }
  p.expected_sq_residual = r.squaredNorm() + trace;
  p.completed = y;
  for (Eigen::Index i = 0; i < D; ++i) {
    if (std::isfinite(y(i))) continue;
    p.completed(i) = sp.b(i) + (m > 0 ? sp.H.row(i).dot(p.mean) : 0.0);
  }
  return p;
}

double correlation(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const Eigen::VectorXd ac = a.array() - a.mean(), bc = b.array() - b.mean();
  const double den = ac.norm() * bc.norm();
  return den > 0.0 ? ac.dot(bc) / den : 0.0;
}

}  // namespace

void validate(const AdaptationConfig& cfg) {
  if (!(cfg.prior_strides >= 0.0 && cfg.prior_strides <= 1e6)) {
    throw std::invalid_argument("adaptation config: prior_strides = " + std::to_string(cfg.prior_strides) +
                                " is invalid (allowed: 0..1e6)");
  }
  if (!(cfg.min_joint_correlation >= -1.0 && cfg.min_joint_correlation <= 1.0)) {
    throw std::invalid_argument("adaptation config: min_joint_correlation = " +
                                std::to_string(cfg.min_joint_correlation) + " is invalid (allowed: -1..1)");
  }
  if (!(cfg.strides.min_stride_s > 0 && cfg.strides.min_stride_s < cfg.strides.max_stride_s)) {
    throw std::invalid_argument("adaptation config: strides.min_stride_s/max_stride_s must satisfy 0 < min < max");
  }
}

std::string AdaptationReport::summary() const {
  std::ostringstream o;
  o << "trials " << trials << ", strides used " << strides() << " (L " << strides_left << ", R " << strides_right
    << ") of " << segmentation.candidates << " candidates";
  for (const auto& [reason, n] : segmentation.rejected) o << "\n  rejected " << n << ": " << reason;
  for (const auto& [trial, why] : trials_rejected) o << "\n  trial " << trial << " not used: " << why;
  o << "\n  strides without FF " << missing_ff << ", HO " << missing_ho << ", TO " << missing_to;
  o << "\n  mean velocity vs model (correlation / RMS change, rad per stride):";
  for (Joint j : kAllJoints) {
    const auto i = static_cast<std::size_t>(j);
    o << " " << to_string(j) << " " << joint_correlation[i] << " / " << mean_shift_rms[i];
  }
  o << "\n  mean event timing:";
  for (int e = 0; e < kModelEvents; ++e) {
    const auto i = static_cast<std::size_t>(e);
    o << " " << to_string(kModelledEvents[i]) << " " << event_mean_before[i] << " -> " << event_mean_after[i];
  }
  o << "\n  sigma2 " << sigma2_before << " (person's strides " << sigma2_data << ") -> " << sigma2_after;
  return o.str();
}

Trial trial_head(const Trial& trial, double seconds) {
  if (!(seconds > 0.0) || trial.samples() < 2) throw AdaptationError("calibration time must be > 0 s");
  const double t_end = trial.time_s(0) + seconds;
  Eigen::Index n = 0;
  while (n < trial.samples() && trial.time_s(n) <= t_end) ++n;
  if (n < 2) throw AdaptationError(trial.trial_name + ": fewer than 2 samples in the first " + std::to_string(seconds) + " s");
  Trial out = trial;
  out.time_s = trial.time_s.head(n);
  out.angles_rad = trial.angles_rad.topRows(n);
  out.events.clear();
  for (const EventMark& e : trial.events)
    if (e.time_s <= out.time_s(n - 1)) out.events.push_back(e);
  return out;
}

GaitModel adapt_model(const GaitModel& generic, const BaseModelInfo& base, const Dataset& person,
                      const AdaptationConfig& cfg, AdaptationReport* report_out) {
  validate(cfg);
  const ModelHyperparameters& h = generic.hyperparameters();
  const int d = h.points, m = h.modes, K = h.harmonics;
  const Eigen::Index D = 3 * d + 3;

  // The person's strides exactly as training builds them (eq. 1-5, same d, weights, filter).
  TrainingConfig tc = training_config_of(generic);
  tc.strides = cfg.strides;
  TrainingReport tr;
  StrideMatrix sm = build_stride_matrix(person, tc, tr);
  AdaptationReport rep;
  rep.trials = tr.trials;
  rep.strides_left = tr.strides_left;
  rep.strides_right = tr.strides_right;
  rep.segmentation = tr.segmentation;
  rep.trials_rejected = tr.trials_rejected;
  rep.missing_ff = tr.missing_ff;
  rep.missing_ho = tr.missing_ho;
  rep.missing_to = tr.missing_to;
  const Eigen::Index n = sm.Y.rows();
  if (n == 0) {
    throw AdaptationError("no usable stride in the data (" + std::to_string(tr.segmentation.candidates) +
                          " candidates): adaptation needs IC->IC strides with their events\n" + rep.summary());
  }
  // Events the generic model does not describe stay as they are: treat them as unobserved.
  for (int e = 0; e < kModelEvents; ++e)
    if (!generic.event_available()[static_cast<std::size_t>(e)]) sm.Y.col(3 * d + e).setConstant(kNaN);

  const StrideSpace sp = stride_space(generic);
  const double sigma2 = generic.sigma2();

  // G41: the mean stride of each joint must look like the model's, and not much more like
  // another joint's (a sign convention or column order other than the trial format's).
  const Eigen::VectorXd ybar = sm.Y.leftCols(3 * d).colwise().mean().transpose();
  auto corr = [&](Joint data_joint, Joint model_joint) {
    return correlation(ybar.segment(static_cast<int>(data_joint) * d, d), sp.b.segment(static_cast<int>(model_joint) * d, d));
  };
  std::string all = "correlations hip/knee/ankle:";
  for (Joint j : kAllJoints) {
    rep.joint_correlation[static_cast<std::size_t>(j)] = corr(j, j);
    all += " " + std::to_string(corr(j, j));
  }
  for (Joint j : kAllJoints) {
    if (cfg.min_joint_correlation <= -1.0) break;  // the check is off
    const double r = rep.joint_correlation[static_cast<std::size_t>(j)];
    if (!(r >= cfg.min_joint_correlation)) {
      throw AdaptationError(std::string("the data's mean ") + to_string(j) + " velocity over the stride correlates " +
                            std::to_string(r) + " with the model's (need >= " +
                            std::to_string(cfg.min_joint_correlation) +
                            "): another sign convention (flexion +, dorsiflexion +) or joint layout, or events "
                            "not on the angles' time axis? (" + all + ")");
    }
    for (Joint k : kAllJoints) {
      const double rk = corr(j, k);
      if (k != j && rk > r + kSwapMargin) {
        throw AdaptationError(std::string("the data's mean ") + to_string(j) + " velocity looks like the model's " +
                              to_string(k) + " (correlation " + std::to_string(rk) + " vs " + std::to_string(r) +
                              "): columns in another order than hip, knee, ankle?");
      }
    }
  }

  // G40: E-step under the generic model, then the conjugate MAP update of b (eq. G40a/G40b).
  const double n0 = cfg.prior_strides;
  Eigen::VectorXd sum = n0 * sp.b;
  Eigen::VectorXd weight = Eigen::VectorXd::Constant(D, n0);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::VectorXd y = sm.Y.row(i).transpose();
    const Posterior p = posterior(y, sp, sigma2);
    Eigen::VectorXd contribution = p.completed;
    if (!cfg.recenter_latent && m > 0) contribution -= sp.H * p.mean;  // G40a: y_i - H E[x*_i]
    for (Eigen::Index c = 0; c < D; ++c) {
      // An event the generic model lacks keeps its (unused) mean; a missing entry of a modelled
      // one contributes its conditional mean H E[x*_i] + b (the E-step's imputation).
      if (c >= 3 * d && !generic.event_available()[static_cast<std::size_t>(c - 3 * d)]) continue;
      sum(c) += contribution(c);
      weight(c) += 1.0;
    }
  }
  Eigen::VectorXd b_new = sp.b;
  for (Eigen::Index c = 0; c < D; ++c)
    if (weight(c) > 0.0) b_new(c) = sum(c) / weight(c);

  // G40c: sigma^2 from the person's residuals under the adapted mean, pooled with n0 strides
  // at the generic value, and never below it (a few strides would otherwise look too certain).
  StrideSpace adapted = sp;
  adapted.b = b_new;
  double sq = 0.0;
  long long obs = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Posterior p = posterior(sm.Y.row(i).transpose(), adapted, sigma2);
    sq += p.expected_sq_residual;
    obs += p.observed;
  }
  rep.sigma2_before = sigma2;
  rep.sigma2_data = obs > 0 ? sq / static_cast<double>(obs) : sigma2;
  const double pooled = (n0 * static_cast<double>(D) * sigma2 + sq) / (n0 * static_cast<double>(D) + static_cast<double>(obs));
  const double sigma2_new = std::max(sigma2, pooled);
  rep.sigma2_after = sigma2_new;

  // Back to the model's form: Fourier coefficients of the change of b_j (eq. 11), event means.
  Eigen::VectorXd s(d);
  for (int i = 0; i < d; ++i) s(i) = static_cast<double>(i) / (d - 1);
  Eigen::MatrixXd C = generic.joint_coefficients();
  for (int j = 0; j < kJointsPerLeg; ++j) {
    const Eigen::VectorXd delta = b_new.segment(j * d, d) - sp.b.segment(j * d, d);
    rep.mean_shift_rms[static_cast<std::size_t>(j)] = std::sqrt(delta.squaredNorm() / d);
    C.col(j * (m + 1) + m) += fit_fourier(s, delta, K).col(0);
  }
  Eigen::Vector3d event_b = generic.event_mean();
  for (int e = 0; e < kModelEvents; ++e) {
    rep.event_mean_before[static_cast<std::size_t>(e)] = event_b(e);
    event_b(e) = b_new(3 * d + e) / h.event_weight[static_cast<std::size_t>(e)];
    rep.event_mean_after[static_cast<std::size_t>(e)] = event_b(e);
  }

  // Stride-time statistics: the range widened to the person's, the mean by the same rule.
  ModelTrainingStats st = generic.stats();
  double tsum = 0.0;
  for (const Stride& stride : sm.strides) {
    st.stride_time_min_s = std::min(st.stride_time_min_s, stride.stride_time_s());
    st.stride_time_max_s = std::max(st.stride_time_max_s, stride.stride_time_s());
    tsum += stride.stride_time_s();
  }
  st.stride_time_mean_s = (n0 * st.stride_time_mean_s + tsum) / (n0 + static_cast<double>(n));

  ModelProvenance pv;
  std::map<std::size_t, int> per_trial;
  for (const Stride& stride : sm.strides) per_trial[stride.trial_index] += 1;
  for (std::size_t ti = 0; ti < person.trials.size(); ++ti) {
    const Trial& t = person.trials[ti];
    pv.files.push_back({t.path, t.path.empty() ? "" : sha256_file(t.path), per_trial.count(ti) ? per_trial[ti] : 0});
    if (!t.events_path.empty()) pv.files.push_back({t.events_path, sha256_file(t.events_path), 0});
  }
  for (const auto& e : person.report.entries)
    if (!e.used && !e.companion) pv.files_rejected[e.path] = 1;
  pv.subjects = static_cast<int>(person.subjects().size());
  pv.strides_used = static_cast<int>(n);
  pv.strides_missing_ff = rep.missing_ff;
  pv.strides_missing_ho = rep.missing_ho;
  pv.strides_missing_to = rep.missing_to;
  pv.strides_rejected = rep.segmentation.rejected;
  pv.solver = "map-adapted";
  pv.created_utc = utc_now();
  pv.tool_version = generic.provenance().tool_version;
  pv.filter_cutoff_hz = tc.filter.cutoff_hz;
  pv.filter_order = tc.filter.order;
  ModelAdaptation ad;
  ad.base_model = base.path;
  ad.base_model_sha256 = !base.sha256.empty() ? base.sha256 : sha256_hex(model_to_json(generic));
  ad.prior_strides = n0;
  ad.strides = static_cast<int>(n);
  ad.recenter_latent = cfg.recenter_latent;
  ad.base_sigma2 = sigma2;
  ad.base_subjects = generic.provenance().subjects;
  ad.base_strides_used = generic.provenance().strides_used;
  ad.created_utc = pv.created_utc;
  pv.adapted_from = ad;

  if (report_out) *report_out = rep;
  const GaitModel adapted_model(h, C, generic.event_modes(), event_b, generic.event_available(), sigma2_new, st, pv);
  // The generic model's G10 uncertainty factors carry over: there is no data here to re-learn them.
  return generic.calibration().calibrated() ? adapted_model.with_calibration(generic.calibration()) : adapted_model;
}

}  // namespace gaitcast

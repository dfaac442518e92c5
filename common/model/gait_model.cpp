#include "model/gait_model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace gaitcast {

GaitModel::GaitModel(ModelHyperparameters hyper, Eigen::MatrixXd joint_coefficients, Eigen::MatrixXd event_modes,
                     Eigen::Vector3d event_mean, std::array<bool, kModelEvents> event_available, double sigma2,
                     ModelTrainingStats stats, ModelProvenance provenance)
    : hyper_(hyper),
      basis_(hyper.harmonics),
      coef_(std::move(joint_coefficients)),
      event_H_(std::move(event_modes)),
      event_b_(event_mean),
      event_available_(event_available),
      sigma2_(sigma2),
      stats_(std::move(stats)),
      provenance_(std::move(provenance)) {
  const int m = hyper_.modes;
  auto fail = [](const std::string& what) { throw std::invalid_argument("GaitModel: " + what); };
  if (m < 0 || m > 64) fail("modes must be in [0, 64], got " + std::to_string(m));
  if (coef_.rows() != basis_.size() || coef_.cols() != kJointsPerLeg * (m + 1)) {
    fail("joint coefficients must be " + std::to_string(basis_.size()) + " x " +
         std::to_string(kJointsPerLeg * (m + 1)) + ", got " + std::to_string(coef_.rows()) + " x " +
         std::to_string(coef_.cols()));
  }
  if (event_H_.rows() != kModelEvents || event_H_.cols() != m) {
    fail("event modes must be 3 x " + std::to_string(m));
  }
  if (!coef_.allFinite() || !event_H_.allFinite() || !event_b_.allFinite()) fail("non-finite coefficient");
  if (!(sigma2_ > 0.0) || !std::isfinite(sigma2_)) fail("sigma2 must be positive and finite");
  for (double w : hyper_.event_weight) {
    if (!(w > 0.0) || !std::isfinite(w)) fail("event weights must be positive and finite");
  }
  if (stats_.latent_min.size() != m) stats_.latent_min = Eigen::VectorXd::Constant(m, -3.0);
  if (stats_.latent_max.size() != m) stats_.latent_max = Eigen::VectorXd::Constant(m, 3.0);
  if (stats_.explained_variance.size() != m) stats_.explained_variance = Eigen::VectorXd::Zero(m);
}

double GaitModel::event_noise_variance(GaitEvent ev) const {
  if (ev == GaitEvent::IC) return 0.0;
  const double w = hyper_.event_weight[static_cast<std::size_t>(model_event_index(ev))];
  return sigma2_ / (w * w);
}

void GaitModel::joint_rows(double s, int order, double* out) const {
  std::array<double, 2 * kMaxHarmonics> phi{};
  basis_.eval(s, order, phi.data());
  const Eigen::Index cols = coef_.cols();
  Eigen::Map<Eigen::RowVectorXd> row(out, cols);
  row.noalias() = Eigen::Map<const Eigen::RowVectorXd>(phi.data(), basis_.size()) * coef_;
}

double GaitModel::joint_value(Joint j, double s, int order, const Eigen::Ref<const Eigen::VectorXd>& xstar) const {
  std::array<double, 2 * kMaxHarmonics> phi{};
  basis_.eval(s, order, phi.data());
  const int m = hyper_.modes;
  const Eigen::Map<const Eigen::RowVectorXd> p(phi.data(), basis_.size());
  const auto block = coef_.middleCols(static_cast<int>(j) * (m + 1), m + 1);
  double value = p.dot(block.col(m));
  if (m > 0) value += (p * block.leftCols(m)).dot(xstar.head(m));
  return value;
}

double GaitModel::event_phase(GaitEvent ev, const Eigen::Ref<const Eigen::VectorXd>& xstar) const {
  if (ev == GaitEvent::IC) return 0.0;
  const int e = model_event_index(ev);
  double s = event_b_(e);
  if (hyper_.modes > 0) s += event_H_.row(e).dot(xstar.head(hyper_.modes));
  return s;
}

Eigen::RowVectorXd GaitModel::event_phase_gradient(GaitEvent ev) const {
  if (ev == GaitEvent::IC) return Eigen::RowVectorXd::Zero(hyper_.modes);
  return event_H_.row(model_event_index(ev));
}

bool GaitModel::has_event(GaitEvent ev) const {
  return ev == GaitEvent::IC || event_available_[static_cast<std::size_t>(model_event_index(ev))];
}

double GaitModel::mean_event_phase(GaitEvent ev) const {
  return ev == GaitEvent::IC ? 0.0 : event_b_(model_event_index(ev));
}

GaitModel GaitModel::mean_only() const {
  ModelHyperparameters h = hyper_;
  const int m = hyper_.modes;
  h.modes = 0;
  Eigen::MatrixXd c(coef_.rows(), kJointsPerLeg);
  for (int j = 0; j < kJointsPerLeg; ++j) c.col(j) = coef_.col(j * (m + 1) + m);
  ModelTrainingStats st = stats_;
  st.latent_min.resize(0);
  st.latent_max.resize(0);
  st.explained_variance.resize(0);
  // PPCA with m = 0 puts all variance in the residual: sigma2_0 = trace(S) / D. That is what
  // training with --modes 0 yields, so the baseline of Fig. 7 is the same either way.
  const double D = 3.0 * hyper_.points + 3.0;
  const double sigma2_0 = stats_.total_variance > 0.0 ? stats_.total_variance / D : sigma2_;
  return GaitModel(h, c, Eigen::MatrixXd(kModelEvents, 0), event_b_, event_available_, sigma2_0, st, provenance_);
}

GaitModel GaitModel::with_calibration(const UncertaintyCalibration& c) const {
  auto ok = [](double f) { return std::isfinite(f) && f > 0.0 && f <= 100.0; };
  bool good = ok(c.angle) && ok(c.velocity) && c.folds >= 0 && c.samples >= 0 && c.target > 0.0 && c.target < 1.0;
  for (double f : c.event) good = good && ok(f);
  if (!good) throw std::invalid_argument("calibration: every factor must be in (0, 100], target in (0, 1)");
  GaitModel out = *this;
  out.calibration_ = c;
  return out;
}

GaitModel GaitModel::with_subject_timing(const SubjectTiming& t) const {
  for (int leg = 0; leg < kLegs; ++leg)
    for (GaitEvent ev : kAllEvents) {
      const auto l = static_cast<std::size_t>(leg), k = static_cast<std::size_t>(ev);
      const double o = t.offset[l][k];
      const int n = t.events[l][k];
      if (!std::isfinite(o) || std::abs(o) > 0.5 || n < 0 || n > 1000000 || (n > 0 && !has_event(ev)) || (n == 0 && o != 0.0)) {
        throw std::invalid_argument(std::string("subject timing: ") + to_string(ev) +
                                    " needs |offset| <= 0.5 cycles, 0..1e6 events, and none for a kind the model lacks "
                                    "(an offset without events is refused)");
      }
    }
  GaitModel out = *this;
  out.subject_timing_ = t;
  return out;
}

}  // namespace gaitcast

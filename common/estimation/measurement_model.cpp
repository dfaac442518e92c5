#include "estimation/measurement_model.hpp"

#include <array>

namespace gaitcast {

void MeasurementModel::project(const double* xstar, Projection& p) const {
  const int m = model_->modes();
  const int n2k = model_->basis().size();
  const Eigen::MatrixXd& C = model_->joint_coefficients();
  const Eigen::Map<const Eigen::VectorXd> x(xstar, m);
  for (int j = 0; j < kJointsPerLeg; ++j) {
    Eigen::Map<Eigen::VectorXd> c(p.c[j], n2k);
    c.noalias() = C.col(j * (m + 1) + m);
    if (m > 0) c.noalias() += C.middleCols(j * (m + 1), m) * x;
  }
}

void MeasurementModel::leg(double s, const Projection& p, double f[3], double fp[3], double* phi,
                           double* dphi) const {
  const int n2k = model_->basis().size();
  model_->basis().eval01(s, phi, dphi);
  for (int j = 0; j < kJointsPerLeg; ++j) {
    double a = 0.0, b = 0.0;
    for (int i = 0; i < n2k; ++i) {
      a += phi[i] * p.c[j][i];
      b += dphi[i] * p.c[j][i];
    }
    f[j] = a;
    fp[j] = b;
  }
}

void MeasurementModel::predict(const Eigen::Ref<const Eigen::VectorXd>& x, Vector6& h) const {
  Projection p;
  project(x.data() + kIdxLatent, p);
  std::array<double, 2 * kMaxHarmonics> phi{}, dphi{};
  const double v = x(kIdxV);
  const double s[2] = {x(kIdxSl), x(kIdxSl) - x(kIdxDs)};
  for (int leg_i = 0; leg_i < kLegs; ++leg_i) {
    double f[3], fp[3];
    leg(s[leg_i], p, f, fp, phi.data(), dphi.data());
    for (int j = 0; j < kJointsPerLeg; ++j) h(leg_i * kJointsPerLeg + j) = v * f[j];
  }
}

void MeasurementModel::jacobian(const Eigen::Ref<const Eigen::VectorXd>& x, Vector6& h,
                                Eigen::Ref<Eigen::MatrixXd> J) const {
  const int m = model_->modes();
  const int n2k = model_->basis().size();
  Projection p;
  project(x.data() + kIdxLatent, p);
  std::array<double, 2 * kMaxHarmonics> phi{}, dphi{};
  const double v = x(kIdxV);
  const double s[2] = {x(kIdxSl), x(kIdxSl) - x(kIdxDs)};
  const Eigen::MatrixXd& C = model_->joint_coefficients();
  J.setZero();
  for (int leg_i = 0; leg_i < kLegs; ++leg_i) {
    double f[3], fp[3];
    leg(s[leg_i], p, f, fp, phi.data(), dphi.data());
    const Eigen::Map<const Eigen::RowVectorXd> phi_row(phi.data(), n2k);
    for (int j = 0; j < kJointsPerLeg; ++j) {
      const int r = leg_i * kJointsPerLeg + j;
      h(r) = v * f[j];
      J(r, kIdxV) = f[j];                           // dh/dv
      J(r, kIdxSl) = v * fp[j];                     // dh/ds_l (both legs move with s_l)
      if (leg_i == 1) J(r, kIdxDs) = -v * fp[j];    // s_r = s_l - ds
      if (m > 0) J.block(r, kIdxLatent, 1, m).noalias() = v * phi_row * C.middleCols(j * (m + 1), m);
    }
  }
}

}  // namespace gaitcast

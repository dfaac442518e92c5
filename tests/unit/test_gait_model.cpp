#include <gtest/gtest.h>

#include <random>

#include "model/gait_model.hpp"
#include "model_fixture.hpp"

namespace gaitcast {
namespace {

TEST(GaitModel, JointRowsMatchJointValue) {
  const GaitModel model = testing::make_random_model(5, 7);
  Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(5, -1.0, 1.0);
  Eigen::RowVectorXd row(3 * 6);
  for (double s : {0.0, 0.3, 0.999999, 1.7}) {
    for (int order = -1; order <= 3; ++order) {
      model.joint_rows(s, order, row.data());
      for (Joint j : kAllJoints) {
        const int base = static_cast<int>(j) * 6;
        const double from_rows = row.segment(base, 5).dot(x) + row(base + 5);
        EXPECT_NEAR(from_rows, model.joint_value(j, s, order, x), 1e-12);
      }
    }
  }
}

TEST(GaitModel, DerivativesAndIntegralMatchCentralDifferences) {
  const GaitModel model = testing::make_random_model(3, 9, 5);
  const Eigen::VectorXd x = Eigen::VectorXd::Constant(3, 0.7);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> points = {0.0, 1.0 - 1e-7};
  for (int i = 0; i < 10; ++i) points.push_back(u(rng));
  const double h = 1e-6;
  for (double s : points)
    for (int order = -1; order <= 2; ++order)
      for (Joint j : kAllJoints) {
        const double num = (model.joint_value(j, s + h, order, x) - model.joint_value(j, s - h, order, x)) / (2 * h);
        const double ana = model.joint_value(j, s, order + 1, x);
        EXPECT_NEAR(num, ana, 2e-4 * (1 + std::abs(ana))) << "s=" << s << " order=" << order;
      }
}

TEST(GaitModel, EventsFollowEq35) {
  const GaitModel model = testing::make_random_model(4, 5);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(4);
  EXPECT_DOUBLE_EQ(model.event_phase(GaitEvent::TO, x), 0.63);
  EXPECT_DOUBLE_EQ(model.event_phase(GaitEvent::IC, x), 0.0);
  x(1) = 1.0;
  EXPECT_NEAR(model.event_phase(GaitEvent::HO, x), 0.43 + model.event_modes()(1, 1), 1e-15);
  EXPECT_NEAR(model.event_noise_variance(GaitEvent::FF), 0.02 / 2500.0, 1e-18);
}

TEST(GaitModel, MeanOnlyKeepsTheMeanCurves) {
  const GaitModel model = testing::make_random_model(4, 5);
  const GaitModel mean = model.mean_only();
  EXPECT_EQ(mean.modes(), 0);
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(4);
  for (Joint j : kAllJoints)
    EXPECT_NEAR(mean.joint_value(j, 0.4, 0, Eigen::VectorXd(0)), model.joint_value(j, 0.4, 0, x0), 1e-14);
  EXPECT_NEAR(mean.sigma2(), 12.0 / 153.0, 1e-14);
}

TEST(GaitModel, RejectsInconsistentSizes) {
  ModelHyperparameters h;
  h.modes = 2;
  h.harmonics = 3;
  EXPECT_THROW(GaitModel(h, Eigen::MatrixXd::Zero(6, 8), Eigen::MatrixXd::Zero(3, 2), Eigen::Vector3d::Zero(),
                         {true, true, true}, 0.1, {}, {}),
               std::invalid_argument);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(6, 9);
  C(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(GaitModel(h, C, Eigen::MatrixXd::Zero(3, 2), Eigen::Vector3d::Zero(), {true, true, true}, 0.1, {}, {}),
               std::invalid_argument);
}

}  // namespace
}  // namespace gaitcast

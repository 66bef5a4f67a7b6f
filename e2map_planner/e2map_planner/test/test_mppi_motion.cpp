// MPPI building blocks (Williams et al. 2017): configuration, noise, limits, rollouts and the
// Savitzky-Golay smoother, with exact expected numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "e2map_planner/mppi/config.hpp"
#include "e2map_planner/mppi/motion_model.hpp"
#include "e2map_planner/mppi/noise.hpp"

using namespace e2map::mppi;

TEST(MppiConfig, DefaultsAndAuthorsPresetAreValid)
{
  MppiConfig config;
  std::string error;
  EXPECT_TRUE(config.validate(&error)) << error;
  EXPECT_EQ(config.batch_size, 2000);
  EXPECT_EQ(config.time_steps, 56);
  const MppiConfig authors = MppiConfig::authorsPreset();
  EXPECT_TRUE(authors.validate(&error)) << error;
  EXPECT_EQ(authors.batch_size, 2000);
  EXPECT_EQ(authors.time_steps, 15);
  EXPECT_DOUBLE_EQ(authors.model_dt, 0.1);
  EXPECT_DOUBLE_EQ(authors.temperature, 3.0);
  EXPECT_DOUBLE_EQ(authors.controller_frequency, 10.0);
}

TEST(MppiConfig, InvalidFieldsAreNamed)
{
  std::string error;
  MppiConfig c;
  c.batch_size = 0;
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("batch_size"), std::string::npos);
  c = MppiConfig();
  c.temperature = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("temperature"), std::string::npos);
  c = MppiConfig();
  c.vx_min = 1.0;
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("vx_min"), std::string::npos);
  c = MppiConfig();
  c.motion_model = "ackermann";
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("motion_model"), std::string::npos);
  c = MppiConfig();
  c.smoother_window = 6;
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("smoother_window"), std::string::npos);
  MotionModel m = MotionModel::kDiffDrive;
  EXPECT_TRUE(parseMotionModel("omni", &m));
  EXPECT_EQ(m, MotionModel::kOmni);
  EXPECT_FALSE(parseMotionModel("Omni", &m));
  EXPECT_EQ(m, MotionModel::kOmni);
}

TEST(MppiNoise, SeededGaussianSamples)
{
  GaussianNoise a(42), b(42), c(43);
  Eigen::ArrayXXf na(200, 501), nb(200, 501), nc(200, 501);
  a.fill(na, 0.4f);
  b.fill(nb, 0.4f);
  c.fill(nc, 0.4f);
  EXPECT_TRUE((na == nb).all());
  EXPECT_FALSE((na == nc).all());
  EXPECT_TRUE(na.allFinite());
  const double n = static_cast<double>(na.size());
  const double mean = na.cast<double>().sum() / n;
  const double var = (na.cast<double>() - mean).square().sum() / n;
  EXPECT_NEAR(mean, 0.0, 0.003);
  EXPECT_NEAR(std::sqrt(var), 0.4, 0.004);
  // Tails: about 4.55 % beyond two standard deviations.
  const double beyond = static_cast<double>((na.abs() > 0.8f).count()) / n;
  EXPECT_NEAR(beyond, 0.0455, 0.003);
  // Ziggurat tail: about 0.27 % beyond three standard deviations, kurtosis 3.
  const double beyond3 = static_cast<double>((na.abs() > 1.2f).count()) / n;
  EXPECT_NEAR(beyond3, 0.0027, 0.0006);
  const double kurtosis = (na.cast<double>() - mean).pow(4).sum() / n / (var * var);
  EXPECT_NEAR(kurtosis, 3.0, 0.1);
  // Reseeding repeats the stream.
  a.seed(42);
  Eigen::ArrayXXf again(200, 501);
  a.fill(again, 0.4f);
  EXPECT_TRUE((again == na).all());
}

TEST(MppiMotion, VelocityAndAccelerationLimits)
{
  MppiConfig config;  // vx in [-0.35, 0.5], |wz| <= 1.9, ax 3.0, az 3.5, dt 0.05
  ControlArrays c;
  c.resize(1, 6);
  c.vx << 1.0f, 1.0f, 1.0f, 1.0f, -1.0f, -1.0f;
  c.vy.setConstant(0.7f);
  c.wz.setConstant(-5.0f);
  applyControlLimits(config, MotionModel::kDiffDrive, Twist2D{}, c);
  Eigen::ArrayXf vx_expected(6);
  vx_expected << 0.15f, 0.30f, 0.45f, 0.5f, 0.35f, 0.2f;
  EXPECT_TRUE(c.vx.row(0).transpose().isApprox(vx_expected, 1e-6f)) << c.vx;
  EXPECT_TRUE((c.vy == 0.0f).all());
  Eigen::ArrayXf wz_expected(6);
  wz_expected << -0.175f, -0.35f, -0.525f, -0.7f, -0.875f, -1.05f;
  EXPECT_TRUE(c.wz.row(0).transpose().isApprox(wz_expected, 1e-6f)) << c.wz;

  c.vx.setConstant(0.0f);
  c.vy.setConstant(0.7f);
  c.wz.setConstant(0.0f);
  applyControlLimits(config, MotionModel::kOmni, Twist2D{0.0, 0.45, 0.0}, c);
  EXPECT_TRUE((c.vy == 0.5f).all()) << c.vy;  // limit 0.5, reachable at once from 0.45

  // A measured velocity beyond the limits: the limits win over the deceleration limit.
  c.vx.setConstant(0.4f);
  c.wz.setZero();
  applyControlLimits(config, MotionModel::kDiffDrive, Twist2D{1.0, 0.0, 0.0}, c);
  // Rate-limited 0.85, 0.70, 0.55, then the wanted 0.4; capped at vx_max 0.5.
  Eigen::ArrayXf back(6);
  back << 0.5f, 0.5f, 0.5f, 0.4f, 0.4f, 0.4f;
  EXPECT_TRUE(c.vx.row(0).transpose().isApprox(back, 1e-5f)) << c.vx;
}

TEST(MppiMotion, DiffDriveRollout)
{
  ControlArrays c;
  c.resize(1, 3);
  c.vx.setConstant(1.0f);
  c.vy.setZero();
  c.wz << 0.0f, 5.0f, 0.0f;
  Trajectories t;
  rollout(c, Pose2D{1.0, 2.0, 0.0}, 0.1f, t);
  ASSERT_EQ(t.batch(), 1);
  ASSERT_EQ(t.time(), 3);
  EXPECT_NEAR(t.x(0, 0), 1.1f, 1e-6f);
  EXPECT_NEAR(t.x(0, 1), 1.2f, 1e-6f);
  EXPECT_NEAR(t.y(0, 1), 2.0f, 1e-6f);
  EXPECT_NEAR(t.yaw(0, 1), 0.5f, 1e-6f);
  EXPECT_NEAR(t.x(0, 2), 1.2 + 0.1 * std::cos(0.5), 1e-6);
  EXPECT_NEAR(t.y(0, 2), 2.0 + 0.1 * std::sin(0.5), 1e-6);
  EXPECT_NEAR(t.yaw(0, 2), 0.5f, 1e-6f);
}

TEST(MppiMotion, OmniRolloutMovesSideways)
{
  ControlArrays c;
  c.resize(2, 4);
  c.vx.setZero();
  c.vy.setConstant(1.0f);
  c.wz.setZero();
  c.vx.row(1).setConstant(0.5f);  // second sample: diagonal
  Trajectories t;
  rollout(c, Pose2D{1.0, 2.0, M_PI / 2.0}, 0.1f, t);
  // Heading +y: body +y (left) is world -x.
  EXPECT_NEAR(t.x(0, 3), 0.6f, 1e-5f);
  EXPECT_NEAR(t.y(0, 3), 2.0f, 1e-5f);
  EXPECT_NEAR(t.x(1, 3), 0.6f, 1e-5f);
  EXPECT_NEAR(t.y(1, 3), 2.2f, 1e-5f);
}

TEST(MppiSmoother, SavitzkyGolayCoefficients)
{
  Eigen::ArrayXf c5 = savitzkyGolayCoefficients(5);
  Eigen::ArrayXf e5(5);
  e5 << -3.0f, 12.0f, 17.0f, 12.0f, -3.0f;
  EXPECT_TRUE(c5.isApprox(e5 / 35.0f, 1e-6f)) << c5.transpose();
  Eigen::ArrayXf c9 = savitzkyGolayCoefficients(9);
  Eigen::ArrayXf e9(9);
  e9 << -21.0f, 14.0f, 39.0f, 54.0f, 59.0f, 54.0f, 39.0f, 14.0f, -21.0f;
  EXPECT_TRUE(c9.isApprox(e9 / 231.0f, 1e-6f)) << c9.transpose();
  EXPECT_NEAR(c9.sum(), 1.0f, 1e-6f);
}

TEST(MppiSmoother, KeepsQuadraticsAndDampsNoise)
{
  // A quadratic sequence with matching history is reproduced exactly away from the right edge.
  Eigen::ArrayXf q(12);
  std::vector<float> history;
  for (int i = -4; i < 0; ++i)
    history.push_back(0.01f * i * i - 0.1f * i + 0.2f);
  for (int i = 0; i < 12; ++i)
    q(i) = 0.01f * i * i - 0.1f * i + 0.2f;
  Eigen::ArrayXf s = q;
  savitzkyGolaySmooth(s, history, 9);
  EXPECT_TRUE(s.head(8).isApprox(q.head(8), 1e-5f)) << s.transpose();
  // Alternating noise is damped: +-1 becomes +-|sum (-1)^i c_i| = 41 / 231.
  Eigen::ArrayXf z(20);
  for (int i = 0; i < 20; ++i)
    z(i) = (i % 2 == 0) ? 1.0f : -1.0f;
  std::vector<float> zh = {1.0f, -1.0f, 1.0f, -1.0f};
  savitzkyGolaySmooth(z, zh, 9);
  EXPECT_NEAR(std::abs(z(8)), 41.0f / 231.0f, 1e-5f);
  // Window 0/1 disables smoothing.
  Eigen::ArrayXf u = q;
  savitzkyGolaySmooth(u, history, 1);
  EXPECT_TRUE((u == q).all());
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

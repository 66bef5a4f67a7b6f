// ICP refinement (icp_refiner.hpp) on the synthetic room: a good scan pulls an offset guess
// to the truth; a scan that overlaps nothing in the map leaves the guess; the localizer with
// icp_refine reports the refined pose and without it the filter mean.
#include <cmath>

#include <gtest/gtest.h>

#include <e2map_localization/icp_refiner.hpp>
#include <e2map_localization/monte_carlo_localizer.hpp>

#include "synthetic_scan.hpp"

namespace e2map
{
namespace
{

double distance(const Pose2& a, const Pose2& b)
{
  return std::hypot(a.x - b.x, a.y - b.y);
}

double yawError(double a, double b)
{
  return std::abs(std::atan2(std::sin(a - b), std::cos(a - b)));
}

TEST(IcpRefiner, PullsAnOffsetGuessToTheTruth)
{
  const test::SyntheticRoom room = test::makeRoom();
  IcpRefiner icp{LocalizerParams{}};
  icp.setMap(room.geometry, room.occupancy);
  const Pose2 truth{2.0, 1.7, 0.3};
  const LaserScan2D scan = test::castScan(room, truth);
  const Pose2 guess{truth.x + 0.15, truth.y - 0.10, truth.yaw + 0.08};
  const IcpOutcome out = icp.refine(guess, scan);
  ASSERT_TRUE(out.accepted) << out.reason;
  EXPECT_GT(out.goodness, 0.9);
  EXPECT_LT(distance(out.pose, truth), 0.03);  // the guess is 0.18 m off
  EXPECT_LT(distance(out.pose, truth), 0.2 * distance(guess, truth));
  EXPECT_LT(yawError(out.pose.yaw, truth.yaw), 0.02);  // the guess 0.08 rad
}

TEST(IcpRefiner, NoOverlapLeavesTheGuess)
{
  const test::SyntheticRoom room = test::makeRoom();
  IcpRefiner icp{LocalizerParams{}};
  icp.setMap(room.geometry, room.occupancy);
  // Something unmapped close around the robot, more than 1 m from every wall: nothing matches.
  LaserScan2D scan = test::castScan(room, Pose2{3.0, 1.5, 0.0});
  for (float& r : scan.ranges)
    r = 0.3f;
  const Pose2 guess{3.0, 1.5, 0.0};
  const IcpOutcome out = icp.refine(guess, scan);
  EXPECT_FALSE(out.accepted);
  EXPECT_FALSE(out.reason.empty());
  EXPECT_LT(out.goodness, 0.7);
  EXPECT_EQ(out.pose.x, guess.x);
  EXPECT_EQ(out.pose.y, guess.y);
  EXPECT_EQ(out.pose.yaw, guess.yaw);
}

TEST(IcpRefiner, TooFewBeamsAreRefused)
{
  const test::SyntheticRoom room = test::makeRoom();
  IcpRefiner icp{LocalizerParams{}};
  icp.setMap(room.geometry, room.occupancy);
  LaserScan2D scan = test::castScan(room, Pose2{2.0, 1.7, 0.3});
  for (std::size_t i = 5; i < scan.ranges.size(); ++i)
    scan.ranges[i] = std::nanf("");
  EXPECT_FALSE(icp.refine(Pose2{2.0, 1.7, 0.3}, scan).accepted);
}

TEST(IcpRefiner, LocalizerReportsTheRefinedPoseOnlyWhenEnabled)
{
  const test::SyntheticRoom room = test::makeRoom();
  const Pose2 truth{2.0, 1.7, 0.3};
  const LaserScan2D scan = test::castScan(room, truth);
  for (const bool enabled : {false, true})
  {
    LocalizerParams params;
    params.icp_refine = enabled;
    MonteCarloLocalizer mcl(params);
    ASSERT_TRUE(mcl.setMap(room.geometry, room.occupancy).ok());
    ASSERT_TRUE(mcl.setInitialPose(Pose2{truth.x + 0.1, truth.y - 0.1, truth.yaw + 0.05}, 0.1, 0.05).ok());
    ASSERT_TRUE(mcl.update(Pose2{}, scan).ok());
    const LocalizationEstimate& e = mcl.estimate();
    EXPECT_EQ(e.icp_refined, enabled);
    if (enabled)
    {
      EXPECT_LT(distance(e.pose, truth), 0.03);
      EXPECT_LE(distance(e.pose, truth), distance(e.filter_mean, truth) + 1e-9);
    }
    else
    {
      EXPECT_EQ(e.pose.x, e.filter_mean.x);
      EXPECT_EQ(e.pose.y, e.filter_mean.y);
    }
  }
}

}  // namespace
}  // namespace e2map

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

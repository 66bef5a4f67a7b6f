// The MPPI critics load through pluginlib under the names in mppi_critics.xml, with the
// same defaults as the core factory (ROS side of the MPPI part; needs the devel space).
#include <gtest/gtest.h>

#include <pluginlib/class_loader.hpp>

#include "e2map_planner/mppi/critic.hpp"
#include "e2map_planner/mppi/critic_factory.hpp"

TEST(MppiPlugins, EveryCriticLoadsByPluginName)
{
  pluginlib::ClassLoader<e2map::mppi::Critic> loader("e2map_planner", "e2map::mppi::Critic");
  for (const std::string& type : e2map::mppi::availableCriticTypes())
  {
    const std::string name = "e2map_mppi/" + type;
    ASSERT_TRUE(loader.isClassAvailable(name)) << name;
    // createUniqueInstance exists in Noetic's pluginlib and in Debian's (ROS 2 based) one.
    std::shared_ptr<e2map::mppi::Critic> critic = loader.createUniqueInstance(name);
    ASSERT_TRUE(critic) << name;
    EXPECT_EQ(critic->type(), type);
    EXPECT_EQ(critic->parameters(), e2map::mppi::createCritic(type)->parameters()) << name;
  }
  EXPECT_EQ(loader.getDeclaredClasses().size(), e2map::mppi::availableCriticTypes().size());
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

// Shared pieces of the MPPI controller gtests (test_mppi_controller*.cpp): a fixed-seed
// config, straight paths, test cost grids (costmap::Costmap2D snapshots) and a closed-loop
// simulation with the controller's own kinematic model.
#pragma once

#include <cmath>
#include <memory>
#include <vector>

#include "e2map_core/costmap/cost_values.hpp"
#include "e2map_core/costmap/costmap_2d.hpp"
#include "e2map_planner/mppi/controller.hpp"

namespace e2map
{
namespace mppi
{
namespace test
{
using costmap::Costmap2D;

inline MppiConfig testConfig(uint64_t seed = 42)
{
  MppiConfig c;
  c.batch_size = 1000;
  c.time_steps = 56;
  c.seed = seed;
  return c;
}

inline std::vector<Pose2D> straightPath(double x0, double x1, double theta_goal, double step = 0.05)
{
  std::vector<Pose2D> path;
  const int n = static_cast<int>(std::lround(std::abs(x1 - x0) / step));
  const double dir = x1 >= x0 ? 0.0 : M_PI;
  for (int i = 0; i <= n; ++i)
    path.push_back(Pose2D{x0 + (x1 - x0) * i / n, 0.0, dir});
  path.back().theta = theta_goal;
  return path;
}

// Grid covering [-1, 5] x [-2, 2] at 0.05 m; `cost(x, y)` gives each cell's value (at its centre).
template <typename F>
std::shared_ptr<const Costmap2D> makeGrid(F cost)
{
  auto g = std::make_shared<Costmap2D>(120, 80, 0.05, -1.0, -2.0);
  for (int iy = 0; iy < g->sizeY(); ++iy)
    for (int ix = 0; ix < g->sizeX(); ++ix)
    {
      double x = 0.0, y = 0.0;
      g->mapToWorld(ix, iy, x, y);
      g->setCost(ix, iy, cost(x, y));
    }
  return g;
}

// Lethal disc of radius 0.25 m, inscribed ring to 0.4 m, then costmap_2d-style inflation
// 252 exp(-10 (d - 0.4)) out to 1 m.
inline std::shared_ptr<const Costmap2D> obstacleGrid(double cx, double cy)
{
  return makeGrid([cx, cy](double x, double y) -> uint8_t {
    const double d = std::hypot(x - cx, y - cy);
    if (d < 0.25)
      return costmap::kLethalObstacle;
    if (d < 0.4)
      return costmap::kInscribedInflatedObstacle;
    if (d < 1.0)
      return static_cast<uint8_t>(std::lround(costmap::kMaxNonObstacle * std::exp(-10.0 * (d - 0.4))));
    return 0;
  });
}

// Emotion-like Gaussian cost blob, peak 200, sigma 0.3 m.
inline std::shared_ptr<const Costmap2D> blobGrid(double cx, double cy)
{
  return makeGrid([cx, cy](double x, double y) -> uint8_t {
    const double d2 = (x - cx) * (x - cx) + (y - cy) * (y - cy);
    return static_cast<uint8_t>(std::lround(200.0 * std::exp(-d2 / (2.0 * 0.09))));
  });
}

struct SimRun
{
  std::vector<RobotState> states;  ///< executed states, one per control cycle
  std::vector<Twist2D> cmds;
  int steps_to_goal = -1;  ///< first cycle within tolerance of the goal, -1 if never
  bool all_ok = true;
};

// Integrates the commands exactly with the controller's model at the controller rate.
inline SimRun simulate(MppiController& controller, RobotState state, const Pose2D& goal, int cycles, double tol = 0.1)
{
  SimRun run;
  const double dt = 1.0 / controller.config().controller_frequency;
  for (int k = 0; k < cycles; ++k)
  {
    const MppiResult r = controller.computeVelocity(state);
    run.all_ok = run.all_ok && r.ok();
    run.cmds.push_back(r.cmd);
    const double th = state.pose.theta;
    state.pose.x += (r.cmd.vx * std::cos(th) - r.cmd.vy * std::sin(th)) * dt;
    state.pose.y += (r.cmd.vx * std::sin(th) + r.cmd.vy * std::cos(th)) * dt;
    state.pose.theta += r.cmd.wz * dt;
    state.velocity = r.cmd;
    run.states.push_back(state);
    if (run.steps_to_goal < 0 && std::hypot(state.pose.x - goal.x, state.pose.y - goal.y) < tol)
      run.steps_to_goal = k + 1;
  }
  return run;
}

inline double headingError(double a, double b)
{
  return std::abs(std::remainder(a - b, 2.0 * M_PI));
}
}  // namespace test
}  // namespace mppi
}  // namespace e2map

// Benchmark of one full MPPI optimisation (Williams et al. 2017) with the default critics,
// single thread. Prints one JSON object (figure name -> number) on stdout; run through
// bench/bench_mppi.sh. Figures are medians over the repeats. The main figures are the
// thread's CPU time per computeVelocity call (robust on a shared machine); the *_wall_*
// figures are wall-clock time (equal on an idle machine).
//   e2map_mppi_bench [repeats]

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include <time.h>

#include "e2map_core/costmap/cost_values.hpp"
#include "e2map_core/costmap/costmap_2d.hpp"
#include "e2map_planner/mppi/controller.hpp"

namespace
{
namespace costmap = e2map::costmap;
using e2map::mppi::MppiConfig;
using e2map::mppi::MppiController;
using e2map::mppi::Pose2D;
using e2map::mppi::RobotState;

// An 8 m x 8 m grid at 0.05 m with a lethal box, an inflation-like ring and an emotion blob.
std::shared_ptr<const costmap::Costmap2D> makeGrid()
{
  auto grid = std::make_shared<costmap::Costmap2D>(160, 160, 0.05, -1.0, -4.0);
  for (int iy = 0; iy < grid->sizeY(); ++iy)
  {
    for (int ix = 0; ix < grid->sizeX(); ++ix)
    {
      double x = 0.0, y = 0.0;
      grid->mapToWorld(ix, iy, x, y);
      const double d_box = std::hypot(x - 2.5, y - 0.9);
      const double d_blob = std::hypot(x - 4.0, y + 0.8);
      int c = static_cast<int>(std::lround(200.0 * std::exp(-d_blob * d_blob / 0.18)));
      if (d_box < 0.3)
        c = costmap::kLethalObstacle;
      else if (d_box < 0.5)
        c = std::max<int>(c, costmap::kInscribedInflatedObstacle);
      else if (d_box < 1.0)
        c = std::max(c, static_cast<int>(costmap::kMaxNonObstacle * std::exp(-3.0 * (d_box - 0.5))));
      grid->setCost(ix, iy, static_cast<uint8_t>(std::min<int>(c, costmap::kLethalObstacle)));
    }
  }
  return grid;
}

// A gently curved 6 m path sampled every 0.05 m, as a grid planner would return.
std::vector<Pose2D> makePath()
{
  std::vector<Pose2D> path;
  for (int i = 0; i <= 120; ++i)
  {
    const double x = 0.05 * i;
    const double y = 0.3 * std::sin(x * 0.6);
    path.push_back(Pose2D{x, y, std::atan(0.18 * std::cos(x * 0.6))});
  }
  return path;
}

double threadCpuMs()
{
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

struct Timing
{
  double cpu_ms;
  double wall_ms;
};

double median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

Timing medianCycle(const MppiConfig& config, int repeats)
{
  MppiController controller(config);
  controller.setPath(makePath());
  controller.setCostmap(makeGrid());
  RobotState state;
  state.pose = Pose2D{0.5, 0.3 * std::sin(0.3), 0.15};
  state.velocity.vx = 0.3;
  for (int i = 0; i < 3; ++i)
  {
    controller.computeVelocity(state);  // warm-up (allocations, caches)
  }
  std::vector<double> cpu, wall;
  for (int i = 0; i < repeats; ++i)
  {
    const double c0 = threadCpuMs();
    const auto t0 = std::chrono::steady_clock::now();
    const auto result = controller.computeVelocity(state);
    const auto t1 = std::chrono::steady_clock::now();
    const double c1 = threadCpuMs();
    if (!result.ok())
    {
      std::fprintf(stderr, "computeVelocity failed: %s\n", result.message.c_str());
      std::exit(1);
    }
    wall.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    cpu.push_back(c1 - c0);
  }
  return Timing{median(cpu), median(wall)};
}
}  // namespace

int main(int argc, char** argv)
{
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 50;
  MppiConfig big;  // defaults: 2000 x 56, dt 0.05
  big.batch_size = 2000;
  big.time_steps = 56;
  big.seed = 7;
  MppiConfig authors = MppiConfig::authorsPreset();
  authors.seed = 7;
  const Timing t_big = medianCycle(big, repeats);
  const Timing t_authors = medianCycle(authors, repeats);
  const double ns_per = t_big.cpu_ms * 1.0e6 / (static_cast<double>(big.batch_size) * big.time_steps);
  std::printf("{\"mppi_cycle_ms_2000x56\": %.4f, \"mppi_ns_per_sample_step\": %.3f, "
              "\"mppi_cycle_ms_authors_preset\": %.4f, \"mppi_cycle_wall_ms_2000x56\": %.4f, "
              "\"mppi_cycle_wall_ms_authors_preset\": %.4f}\n",
              t_big.cpu_ms, ns_per, t_authors.cpu_ms, t_big.wall_ms, t_authors.wall_ms);
  return 0;
}

// Benchmark of one full MPPI optimisation (Williams et al. 2017) with the default critics,
// single thread. Prints one JSON object (figure name -> number) on stdout; run through
// bench/bench_mppi.sh. Figures are medians over the repeats.
//   e2map_mppi_bench [repeats]

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "e2map_planner/mppi/controller.hpp"

namespace
{
using e2map::mppi::CostGrid;
using e2map::mppi::MppiConfig;
using e2map::mppi::MppiController;
using e2map::mppi::Pose2D;
using e2map::mppi::RobotState;

// An 8 m x 8 m grid at 0.05 m with a lethal box, an inflation-like ring and an emotion blob.
CostGrid makeGrid()
{
  CostGrid grid;
  grid.width = 160;
  grid.height = 160;
  grid.resolution = 0.05;
  grid.origin_x = -1.0;
  grid.origin_y = -4.0;
  grid.data.assign(static_cast<size_t>(grid.width * grid.height), 0);
  for (int iy = 0; iy < grid.height; ++iy)
  {
    for (int ix = 0; ix < grid.width; ++ix)
    {
      const double x = grid.origin_x + (ix + 0.5) * grid.resolution;
      const double y = grid.origin_y + (iy + 0.5) * grid.resolution;
      const double d_box = std::hypot(x - 2.5, y - 0.9);
      const double d_blob = std::hypot(x - 4.0, y + 0.8);
      int c = static_cast<int>(std::lround(200.0 * std::exp(-d_blob * d_blob / 0.18)));
      if (d_box < 0.3)
        c = 254;
      else if (d_box < 0.5)
        c = std::max(c, 253);
      else if (d_box < 1.0)
        c = std::max(c, static_cast<int>(252.0 * std::exp(-3.0 * (d_box - 0.5))));
      grid.data[static_cast<size_t>(iy * grid.width + ix)] = static_cast<uint8_t>(std::min(c, 254));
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
    path.push_back(Pose2D{ x, y, std::atan(0.18 * std::cos(x * 0.6)) });
  }
  return path;
}

double medianCycleMs(const MppiConfig& config, int repeats)
{
  MppiController controller(config);
  controller.setPath(makePath());
  controller.setCostGrid(makeGrid());
  RobotState state;
  state.pose = Pose2D{ 0.5, 0.3 * std::sin(0.3), 0.15 };
  state.velocity.vx = 0.3;
  for (int i = 0; i < 3; ++i)
  {
    controller.computeVelocity(state);  // warm-up (allocations, caches)
  }
  std::vector<double> ms;
  for (int i = 0; i < repeats; ++i)
  {
    const auto t0 = std::chrono::steady_clock::now();
    const auto result = controller.computeVelocity(state);
    const auto t1 = std::chrono::steady_clock::now();
    if (!result.ok())
    {
      std::fprintf(stderr, "computeVelocity failed: %s\n", result.message.c_str());
      std::exit(1);
    }
    ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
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
  const double big_ms = medianCycleMs(big, repeats);
  const double authors_ms = medianCycleMs(authors, repeats);
  const double ns_per = big_ms * 1.0e6 / (static_cast<double>(big.batch_size) * big.time_steps);
  std::printf("{\"mppi_cycle_ms_2000x56\": %.4f, \"mppi_ns_per_sample_step\": %.3f, "
              "\"mppi_cycle_ms_authors_preset\": %.4f}\n",
              big_ms, ns_per, authors_ms);
  return 0;
}

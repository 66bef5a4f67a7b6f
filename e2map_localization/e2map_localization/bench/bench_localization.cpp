// Benchmark (not a test) of one Monte Carlo localization update: 500 particles (fixed count),
// a 360-beam scan ray-cast in the sample room's map, one thread. Run by
// e2map_localization_ros/bench/bench_localization.sh; prints one JSON object.
//   e2map_localization_bench MAP_YAML [REPEATS]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <e2map_core/io/map_server_yaml.hpp>
#include <e2map_localization/monte_carlo_localizer.hpp>

#include "../test/synthetic_scan.hpp"

namespace
{

double median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

/// Median time [ms] of one update with 500 particles and a 360-beam scan of which the filter
/// uses `beams_used` (laser_max_beams); -1 on failure. error_m: final position error.
double timeUpdates(const e2map::test::SyntheticRoom& room, int beams_used, int repeats, double& error_m)
{
  e2map::LocalizerParams params;
  params.kld_adaptive = false;
  params.fixed_particles = 500;
  params.laser_max_beams = beams_used;
  e2map::MonteCarloLocalizer mcl(params);
  // A drive back and forth over 2 m from the start pose of config/worlds/room.yaml.
  e2map::Pose2 truth{1.0, 1.5, 0.0};
  if (!mcl.setMap(room.geometry, room.occupancy).ok() || !mcl.setInitialPose(truth, 0.1, 0.05).ok())
    return -1.0;
  std::vector<double> times;
  for (int k = 0; k < repeats; ++k)
  {
    const double dx = (k / 40) % 2 == 0 ? 0.05 : -0.05;
    const e2map::Pose2 next{truth.x + dx, truth.y, 0.0};
    const e2map::LaserScan2D scan = e2map::test::castScan(room, next, 8.0, 360);
    const auto t0 = std::chrono::steady_clock::now();
    const auto result = mcl.update(e2map::relativePose(truth, next), scan);
    const auto t1 = std::chrono::steady_clock::now();
    if (!result.ok())
    {
      std::fprintf(stderr, "update failed: %s\n", result.message.c_str());
      return -1.0;
    }
    times.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    truth = next;
  }
  error_m = std::hypot(mcl.estimate().pose.x - truth.x, mcl.estimate().pose.y - truth.y);
  return median(times);
}

}  // namespace

int main(int argc, char** argv)
{
  if (argc < 2)
  {
    std::fprintf(stderr, "usage: %s MAP_YAML [REPEATS]\n", argv[0]);
    return 2;
  }
  const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 200;
  e2map::OccupancyMap map;
  const e2map::Status loaded = e2map::loadMapServerYaml(argv[1], map);
  if (!loaded.ok())
  {
    std::fprintf(stderr, "%s\n", loaded.message.c_str());
    return 1;
  }
  const e2map::test::SyntheticRoom room{map.geometry, map.occupancy};
  double error_m = 0.0;
  const double default_ms = timeUpdates(room, 60, repeats, error_m);
  double error_all_m = 0.0;
  const double all_ms = timeUpdates(room, 360, repeats, error_all_m);
  if (!(default_ms >= 0.0 && all_ms >= 0.0))
    return 1;
  std::printf("{\"localization_update_ms\": %.4f, \"localization_update_ms_360_beams_used\": %.4f, "
              "\"localization_bench_error_m\": %.4f}\n",
              default_ms, all_ms, std::max(error_m, error_all_m));
  return 0;
}

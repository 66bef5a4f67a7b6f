// Benchmark of the RGB-D map builder (issue 8): frames of a synthetic 8 m x 8 m room (walls,
// furniture boxes, floor; ids mode with a 384-d table) integrated per second. Not a test: run
// by bench/bench_mapping.sh on one core, which writes the JSON this prints.
//   e2map_bench_mapping [frames]   prints {"mapping_fps": ..., "mapping_fps_320x240": ..., ...}
#include "../test/mapping/synthetic_scene.hpp"

#include <e2map_core/mapping/map_builder.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
#include <vector>

using namespace e2map::mapping;
namespace syn = e2map::mapping::synthetic;

namespace
{

constexpr double kPi = 3.14159265358979323846;
constexpr int kDim = 384;
constexpr int kIds = 12;

syn::Scene room()
{
  syn::Scene s;
  s.floor_id = 1;
  auto add = [&](double x0, double y0, double x1, double y1, double h, uint16_t id) {
    s.boxes.push_back(syn::Box{Eigen::Vector3d(x0, y0, 0.0), Eigen::Vector3d(x1, y1, h), id});
  };
  add(0.0, 0.0, 8.0, 0.1, 2.5, 2);  // walls
  add(0.0, 7.9, 8.0, 8.0, 2.5, 2);
  add(0.0, 0.0, 0.1, 8.0, 2.5, 2);
  add(7.9, 0.0, 8.0, 8.0, 2.5, 2);
  add(4.0, 5.0, 4.1, 7.9, 2.0, 3);   // partition wall
  add(1.0, 5.5, 2.6, 6.4, 0.8, 4);   // sofa
  add(3.0, 3.0, 3.4, 3.4, 0.9, 5);   // chair
  add(5.0, 2.0, 6.2, 2.8, 0.75, 6);  // table
  add(7.2, 6.5, 7.9, 7.2, 1.8, 7);   // refrigerator
  add(6.2, 0.1, 7.8, 0.7, 0.9, 8);   // counter
  add(6.6, 0.2, 7.1, 0.55, 1.2, 9);  // microwave
  add(0.1, 2.0, 0.5, 3.5, 1.8, 10);  // shelf
  add(2.0, 0.1, 3.0, 0.3, 1.5, 11);  // tv
  return s;
}

/// Frames along a loop through the room, looking outwards-forwards.
std::vector<Eigen::Matrix4d> route(int n)
{
  std::vector<Eigen::Matrix4d> poses;
  for (int i = 0; i < n; ++i)
  {
    const double a = 2.0 * kPi * i / n;
    poses.push_back(syn::cameraPose(4.0 + 2.2 * std::cos(a), 3.5 + 2.2 * std::sin(a), 0.5, a + 0.5 * kPi + 0.4, 0.15));
  }
  return poses;
}

struct Figures
{
  double fps;
  double points;
  double points_filtered;
};

Figures run(int w, int h, int frames, const MapBuilderConfig& cfg)
{
  const CameraIntrinsics k = syn::intrinsics(w, h, 70.0 * kPi / 180.0);
  const std::vector<Eigen::Matrix4d> poses = route(frames);
  const syn::Scene scene = room();
  std::vector<syn::Image> images;
  for (const Eigen::Matrix4d& p : poses)
    images.push_back(syn::render(scene, k, p));
  std::mt19937 rng(7);
  std::normal_distribution<float> normal;
  std::vector<float> table(static_cast<std::size_t>(kIds) * kDim);
  for (float& v : table)
    v = normal(rng);
  MapBuilder b(cfg, kDim);
  double points = 0.0, filtered = 0.0;
  // CPU time of this thread: the figure is frames per second of one core, also on a shared machine
  timespec t0{}, t1{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t0);
  for (int i = 0; i < frames; ++i)
  {
    Frame f = syn::frameOf(images[i], k, poses[i]);
    f.ids = ImageView<uint16_t>{images[i].ids.data(), w, h, 1};
    f.table = ImageView<float>{table.data(), kDim, kIds, 1};
    const IntegrateResult r = b.integrate(f);
    if (!r.ok())
    {
      std::fprintf(stderr, "bench_mapping: %s\n", r.message.c_str());
      std::exit(1);
    }
    points += r.stats.points;
    filtered += r.stats.points_filtered;
  }
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t1);
  const double s = static_cast<double>(t1.tv_sec - t0.tv_sec) + 1e-9 * static_cast<double>(t1.tv_nsec - t0.tv_nsec);
  return Figures{frames / s, points / frames, filtered / frames};
}

}  // namespace

int main(int argc, char** argv)
{
  const int frames = argc > 1 ? std::atoi(argv[1]) : 120;
  const MapBuilderConfig fast;
  const Figures small = run(160, 120, frames, fast);
  const Figures large = run(320, 240, frames / 2, fast);
  MapBuilderConfig discrete = fast;  // OctoMap's discretised key collection
  discrete.insertion = InsertionMode::kOctomapDiscrete;
  const Figures octomap_discrete = run(160, 120, frames / 2, discrete);
  MapBuilderConfig plain = fast;  // no VoxelGrid, one ray per point
  plain.voxel_size = 0.0;
  plain.insertion = InsertionMode::kOctomapRays;
  const Figures slow = run(160, 120, frames / 4, plain);
  std::printf("{\"mapping_fps\": %.1f, \"mapping_fps_320x240\": %.1f, \"mapping_fps_octomap_discrete\": %.1f, "
              "\"mapping_fps_unfiltered\": %.1f, "
              "\"mapping_points_per_frame\": %.0f, \"mapping_points_filtered_per_frame\": %.0f}\n",
              small.fps, large.fps, octomap_discrete.fps, slow.fps, small.points, small.points_filtered);
  return 0;
}

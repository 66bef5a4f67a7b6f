// Map builder: back-projection of synthetic depth images of a floor and a box into the grid,
// OctoMap free-space carving of a removed box, and the per-cell feature means.
#include "synthetic_scene.hpp"

#include <e2map_core/e2map.hpp>
#include <e2map_core/mapping/map_builder.hpp>

#include <gtest/gtest.h>

#include <cmath>

using namespace e2map;
using namespace e2map::mapping;
namespace syn = e2map::mapping::synthetic;

namespace
{

constexpr double kPi = 3.14159265358979323846;

int count(const std::vector<int8_t>& grid, int8_t value)
{
  int n = 0;
  for (int8_t c : grid)
    n += c == value;
  return n;
}

int8_t cellAt(const MapBuilder& b, const std::vector<int8_t>& grid, double x, double y)
{
  int ix = 0, iy = 0;
  EXPECT_TRUE(b.geometry().worldToCell(x, y, ix, iy));
  return grid[b.geometry().index(ix, iy)];
}

/// Integrates `scene` seen from `pose` into `b` and expects success.
IntegrateStats see(MapBuilder& b, const syn::Scene& scene, const Eigen::Matrix4d& pose)
{
  const CameraIntrinsics k = syn::intrinsics(160, 120, 80.0 * kPi / 180.0);
  const syn::Image img = syn::render(scene, k, pose);
  const IntegrateResult r = b.integrate(syn::frameOf(img, k, pose));
  EXPECT_TRUE(r.ok()) << r.message;
  return r.stats;
}

syn::Box box()
{
  return syn::Box{Eigen::Vector3d(3.0, 1.5, 0.0), Eigen::Vector3d(3.5, 2.5, 0.6), 2};
}

/// Views of the box (or its place) from the front and both sides, looking down at it.
std::vector<Eigen::Matrix4d> boxViews()
{
  return {syn::cameraPose(1.8, 2.0, 1.5, 0.0, 0.6), syn::cameraPose(3.25, 0.4, 1.5, 0.5 * kPi, 0.6),
          syn::cameraPose(3.25, 3.6, 1.5, -0.5 * kPi, 0.6), syn::cameraPose(4.7, 2.0, 1.5, kPi, 0.6)};
}

/// Integrates the box seen from every view of boxViews() into `b`.
void seeBox(MapBuilder& b)
{
  syn::Scene scene;
  scene.boxes.push_back(box());
  for (const Eigen::Matrix4d& pose : boxViews())
    see(b, scene, pose);
}

/// True if (x, y) lies strictly inside the box's footprint.
bool inBox(double x, double y)
{
  return x > 3.0 && x < 3.5 && y > 1.5 && y < 2.5;
}

}  // namespace

TEST(MapBuilder, FloorFromTiltedCameraIsFreeNeverOccupied)
{
  MapBuilder b(MapBuilderConfig{}, 0);
  const IntegrateStats st = see(b, syn::Scene{}, syn::cameraPose(1.0, 2.0, 1.0, 0.0, kPi / 6.0));
  EXPECT_EQ(st.pixels, 160 * 120);
  EXPECT_GT(st.points, 10000);  // the upper rows look beyond max_depth or at the horizon
  EXPECT_LT(st.points_filtered, st.points);
  const std::vector<int8_t> occ = b.occupancy();
  EXPECT_EQ(count(occ, kOccupiedCell), 0);
  // the optical axis meets the floor 2 m ahead (x = 1 + 2 cos 30 deg = 2.73)
  EXPECT_EQ(cellAt(b, occ, 2.73, 2.0), kFreeCell);
  EXPECT_EQ(cellAt(b, occ, 3.5, 2.3), kFreeCell);
  EXPECT_EQ(cellAt(b, occ, 0.5, 2.0), kUnknownCell);  // behind the camera
  EXPECT_EQ(cellAt(b, occ, 2.0, 7.5), kUnknownCell);  // outside the field of view
  EXPECT_GT(count(occ, kFreeCell), 500);
}

TEST(MapBuilder, BoxOccupiesItsFootprintWithinOneCell)
{
  MapBuilder b(MapBuilderConfig{}, 0);
  seeBox(b);
  const std::vector<int8_t> occ = b.occupancy();
  const GridGeometry& g = b.geometry();
  int inside = 0, footprint = 0;
  for (int iy = 0; iy < g.height(); ++iy)
    for (int ix = 0; ix < g.width(); ++ix)
    {
      double x = 0.0, y = 0.0;
      g.cellToWorld(ix, iy, x, y);  // cell centre
      const bool in_box = inBox(x, y);
      const bool near_box = x > 3.0 - 0.05 && x < 3.5 + 0.05 && y > 1.5 - 0.05 && y < 2.5 + 0.05;
      const bool occupied = occ[g.index(ix, iy)] == kOccupiedCell;
      footprint += in_box;
      inside += in_box && occupied;
      EXPECT_TRUE(!occupied || near_box) << "occupied cell outside the box at " << x << ", " << y;
    }
  EXPECT_EQ(footprint, 10 * 20);
  EXPECT_EQ(inside, footprint);
  EXPECT_EQ(cellAt(b, occ, 2.5, 2.0), kFreeCell);  // in front of the box
}

TEST(MapBuilder, FacesOnCellBoundariesMarkNoFreeCellInFront)
{
  // The box's faces (x 3.0 / 3.5, y 1.5 / 2.5) lie on cell boundaries. Without surface_offset
  // the cells in front of every face a camera sees are marked too (walls one cell too thick);
  // with a 5 mm offset only points within millimetres of an edge, pushed around it by an
  // oblique ray, can mark a cell beside the box's four corners.
  int outside[2] = {0, 0};
  int k = 0;
  for (const double offset : {0.005, 0.0})
  {
    MapBuilderConfig c;
    c.surface_offset = offset;
    MapBuilder b(c, 0);
    seeBox(b);
    const std::vector<int8_t> occ = b.occupancy();
    const GridGeometry& g = b.geometry();
    for (int iy = 0; iy < g.height(); ++iy)
      for (int ix = 0; ix < g.width(); ++ix)
      {
        double x = 0.0, y = 0.0;
        g.cellToWorld(ix, iy, x, y);
        if (inBox(x, y) || occ[g.index(ix, iy)] != kOccupiedCell)
          continue;
        ++outside[k];
        const bool touches = x > 2.95 && x < 3.55 && y > 1.45 && y < 2.55;
        const bool by_corner = touches && (std::abs(x - 3.025) < 0.01 || std::abs(x - 3.475) < 0.01 ||
                                           std::abs(y - 1.525) < 0.01 || std::abs(y - 2.475) < 0.01);
        if (offset > 0.0)
        {
          EXPECT_TRUE(by_corner) << "occupied cell in front of a face at " << x << ", " << y;
        }
      }
    ++k;
  }
  EXPECT_LE(outside[0], 8);                // at most the cells beside the four corners
  EXPECT_GE(outside[1], 20 + outside[0]);  // without the offset: whole rows in front of faces
}

TEST(MapBuilder, RemovedBoxIsCarvedFreeByNewObservations)
{
  MapBuilder b(MapBuilderConfig{}, 0);
  for (int i = 0; i < 3; ++i)
    seeBox(b);
  EXPECT_EQ(cellAt(b, b.occupancy(), 3.25, 2.0), kOccupiedCell);
  int frames = 0;
  for (; frames < 20 && count(b.occupancy(), kOccupiedCell) > 0; ++frames)
    see(b, syn::Scene{}, boxViews()[static_cast<std::size_t>(frames) % 4]);
  const std::vector<int8_t> occ = b.occupancy();
  EXPECT_EQ(count(occ, kOccupiedCell), 0) << "after " << frames << " frames of the empty floor";
  for (double x : {3.05, 3.25, 3.45})
    for (double y : {1.55, 2.0, 2.45})
      EXPECT_EQ(cellAt(b, occ, x, y), kFreeCell) << x << ", " << y;
}

TEST(MapBuilder, WithoutCarvingTheRemovedBoxStays)
{
  MapBuilderConfig c;
  c.carve_free_space = false;
  MapBuilder b(c, 0);
  seeBox(b);
  for (int i = 0; i < 8; ++i)
    see(b, syn::Scene{}, boxViews()[static_cast<std::size_t>(i) % 4]);
  EXPECT_EQ(cellAt(b, b.occupancy(), 3.25, 2.0), kOccupiedCell);
}

TEST(MapBuilder, InsertionModesAgree)
{
  // the same occupied cells; free cells as OctoMap's one-ray-per-point insertion within 2 %
  // (its discretised insertion casts to voxel centres and differs by a few % at the fringe)
  std::vector<std::vector<int8_t>> grids;
  for (InsertionMode mode : {InsertionMode::kScanKeys, InsertionMode::kOctomapRays, InsertionMode::kOctomapDiscrete})
  {
    MapBuilderConfig c;
    c.insertion = mode;
    MapBuilder b(c, 0);
    seeBox(b);
    grids.push_back(b.occupancy());
  }
  const int free_cells = count(grids[0], kFreeCell);
  for (std::size_t m = 1; m < grids.size(); ++m)
  {
    int differ = 0;
    for (std::size_t i = 0; i < grids[0].size(); ++i)
    {
      differ += grids[0][i] != grids[m][i];
      EXPECT_EQ(grids[0][i] == kOccupiedCell, grids[m][i] == kOccupiedCell) << "mode " << m << " cell " << i;
    }
    EXPECT_LT(differ, free_cells / (m == 1 ? 50 : 16)) << "mode " << m;
  }
}

// ROS-free gtests of the combination logic of LayeredCostmap: order of layers, dirty
// windows grown only by what changed, the exact list of changed cells, enable/disable,
// resize and footprint.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "e2map_core/costmap/grid_layer.hpp"
#include "e2map_core/costmap/inflation.hpp"
#include "e2map_core/costmap/layered_costmap.hpp"

using namespace e2map::costmap;
using e2map::CellWindow;

namespace
{
// A layer whose cells the test paints; only painted cells are reported dirty.
class PaintLayer : public GridLayer
{
public:
  explicit PaintLayer(CombinationMethod method, std::uint8_t fill = kNoInformation) : method_(method), fill_(fill) {}
  void paint(int x, int y, std::uint8_t v)
  {
    grid_.setCost(x, y, v);
    touchCell(x, y, pending_);
  }
  void updateBounds(double, double, double, Bounds& bounds) override
  {
    ++bounds_calls;
    bounds.expand(pending_);
    pending_ = Bounds();
  }
  void updateCosts(Costmap2D& master, const CellWindow& window) override
  {
    last_window = window;
    combine(master, window, method_);
  }
  void matchSize() override
  {
    grid_.setDefaultValue(fill_);
    GridLayer::matchSize();
    ++match_calls;
  }
  int bounds_calls = 0;
  int match_calls = 0;
  CellWindow last_window;

protected:
  void onInitialize() override { current_ = true; }

private:
  CombinationMethod method_;
  std::uint8_t fill_;
  Bounds pending_;
};

// Inflation core wrapped as a layer the way the InflationLayer plugin does it.
class TestInflationLayer : public Layer
{
public:
  void updateBounds(double, double, double, Bounds& bounds) override
  {
    if (bounds.empty())
    {
      return;
    }
    const double m = inflator_.cellRadius() * layered_costmap_->costmap().resolution();
    bounds.min_x -= m;
    bounds.min_y -= m;
    bounds.max_x += m;
    bounds.max_y += m;
  }
  void updateCosts(Costmap2D& master, const CellWindow& window) override { inflator_.inflate(master, window); }
  void matchSize() override
  {
    InflationConfig c;
    c.inscribed_radius = layered_costmap_->inscribedRadius();
    std::string error;
    ASSERT_TRUE(inflator_.configure(c, layered_costmap_->costmap().resolution(), error));
  }

protected:
  void onInitialize() override { current_ = true; }

private:
  Inflator inflator_;
};

struct Stack
{
  LayeredCostmap costmap{"map", false};
  std::shared_ptr<PaintLayer> base = std::make_shared<PaintLayer>(CombinationMethod::kTrueOverwrite, kFreeSpace);
  std::shared_ptr<PaintLayer> top = std::make_shared<PaintLayer>(CombinationMethod::kMaximum);
  Stack()
  {
    costmap.addLayer(base);
    base->initialize(&costmap, "base", "", nullptr);
    costmap.addLayer(top);
    top->initialize(&costmap, "top", "", nullptr);
    costmap.resizeMap(50, 40, 0.05, 0.0, 0.0);
  }
};
}  // namespace

TEST(LayeredCostmap, FirstUpdateIsFullThenOnlyWhatChanged)
{
  Stack s;
  EXPECT_EQ(s.base->match_calls, 1);
  UpdateReport r = s.costmap.updateMap(0.0, 0.0, 0.0);
  EXPECT_EQ(r.window, (CellWindow{0, 0, 50, 40}));
  EXPECT_TRUE(r.resized);
  EXPECT_TRUE(r.current);
  EXPECT_EQ(r.changed_cells, 0u);  // all free before and after

  r = s.costmap.updateMap(0.0, 0.0, 0.0);
  EXPECT_TRUE(r.window.empty());
  EXPECT_FALSE(r.resized);

  s.top->paint(7, 3, 100);
  s.top->paint(9, 5, 40);
  r = s.costmap.updateMap(0.0, 0.0, 0.0);
  EXPECT_EQ(r.window, (CellWindow{7, 3, 10, 6}));
  EXPECT_EQ(s.top->last_window, r.window);
  EXPECT_EQ(r.changed_cells, 2u);
  EXPECT_EQ(s.costmap.costmap().cost(7, 3), 100);
  EXPECT_EQ(s.costmap.costmap().cost(9, 5), 40);
  bool resized = false;
  const std::vector<std::size_t> changed = s.costmap.takeChangedCells(&resized);
  EXPECT_TRUE(resized);  // first take after the resize
  EXPECT_TRUE(changed.empty());
}

TEST(LayeredCostmap, ChangedCellsAccumulateUntilTaken)
{
  Stack s;
  s.costmap.updateMap(0, 0, 0);
  s.costmap.takeChangedCells();
  s.top->paint(1, 1, 10);
  s.costmap.updateMap(0, 0, 0);
  s.top->paint(2, 1, 20);
  s.top->paint(1, 1, 10);  // same value again: dirty but not changed
  s.costmap.updateMap(0, 0, 0);
  bool resized = true;
  const std::vector<std::size_t> changed = s.costmap.takeChangedCells(&resized);
  EXPECT_FALSE(resized);
  ASSERT_EQ(changed.size(), 2u);
  EXPECT_EQ(changed[0], 51u);  // (1, 1)
  EXPECT_EQ(changed[1], 52u);  // (2, 1)
  EXPECT_TRUE(s.costmap.takeChangedCells().empty());
}

TEST(LayeredCostmap, CombinationOrderOverwriteThenMaximum)
{
  Stack s;
  s.base->paint(4, 4, 200);
  s.base->paint(5, 4, 30);
  s.top->paint(4, 4, 100);  // lower than the base: base wins
  s.top->paint(5, 4, 90);   // higher: top wins
  s.costmap.updateMap(0, 0, 0);
  EXPECT_EQ(s.costmap.costmap().cost(4, 4), 200);
  EXPECT_EQ(s.costmap.costmap().cost(5, 4), 90);
  // the top layer drops its cost: the base value comes back in that cell
  s.top->paint(5, 4, kNoInformation);
  const UpdateReport r = s.costmap.updateMap(0, 0, 0);
  EXPECT_EQ(r.window, (CellWindow{5, 4, 6, 5}));
  EXPECT_EQ(s.costmap.costmap().cost(5, 4), 30);
  EXPECT_EQ(r.changed_cells, 1u);
}

TEST(LayeredCostmap, NewDataNotificationReachesTheOwnerWhichCanUpdateAtOnce)
{
  Stack s;
  s.costmap.updateMap(0, 0, 0);
  std::vector<std::string> notified;
  std::vector<std::uint8_t> seen;
  s.costmap.setNewDataCallback([&](const std::string& layer) {
    notified.push_back(layer);
    s.costmap.updateMap(0, 0, 0);  // the owner folds the new data in right away
    seen.push_back(s.costmap.costmap().cost(7, 3));
  });
  s.top->paint(7, 3, 120);
  s.costmap.notifyNewData(*s.top);
  ASSERT_EQ(notified, std::vector<std::string>{"top"});
  EXPECT_EQ(seen, std::vector<std::uint8_t>{120});
  // removed: the next notification reaches nobody and the master waits for its next update
  s.costmap.setNewDataCallback({});
  s.top->paint(7, 3, 60);
  s.costmap.notifyNewData(*s.top);
  EXPECT_EQ(notified.size(), 1u);
  EXPECT_EQ(s.costmap.costmap().cost(7, 3), 120);
}

TEST(LayeredCostmap, DisablingALayerRedrawsEverything)
{
  Stack s;
  s.top->paint(10, 10, 150);
  s.costmap.updateMap(0, 0, 0);
  s.costmap.takeChangedCells();
  s.top->setEnabled(false);
  UpdateReport r = s.costmap.updateMap(0, 0, 0);
  EXPECT_EQ(r.window, s.costmap.costmap().fullWindow());
  EXPECT_EQ(s.costmap.costmap().cost(10, 10), 0);
  EXPECT_EQ(r.changed_cells, 1u);
  const int calls = s.top->bounds_calls;
  s.costmap.updateMap(0, 0, 0);
  EXPECT_EQ(s.top->bounds_calls, calls);  // disabled layers are not asked
  s.top->setEnabled(true);
  r = s.costmap.updateMap(0, 0, 0);
  EXPECT_EQ(s.costmap.costmap().cost(10, 10), 150);
  // 150 -> 0 -> 150: the cell is reported once
  EXPECT_EQ(s.costmap.takeChangedCells(), std::vector<std::size_t>{510u});
}

TEST(LayeredCostmap, ResizeMatchesLayersAndReportsIt)
{
  Stack s;
  s.costmap.updateMap(0, 0, 0);
  const auto version = s.costmap.geometryVersion();
  s.costmap.resizeMap(20, 10, 0.1, -1.0, -0.5);
  EXPECT_EQ(s.costmap.geometryVersion(), version + 1);
  EXPECT_EQ(s.base->match_calls, 2);
  EXPECT_TRUE(s.base->grid().sameGeometry(s.costmap.costmap()));
  const UpdateReport r = s.costmap.updateMap(0, 0, 0);
  EXPECT_TRUE(r.resized);
  EXPECT_EQ(r.window, (CellWindow{0, 0, 20, 10}));
}

TEST(LayeredCostmap, InflationGrowsTheDirtyWindowByItsRadius)
{
  LayeredCostmap costmap("map", false);
  auto paint = std::make_shared<PaintLayer>(CombinationMethod::kMaximum);
  auto inflation = std::make_shared<TestInflationLayer>();
  costmap.addLayer(paint);
  paint->initialize(&costmap, "paint", "", nullptr);
  costmap.addLayer(inflation);
  inflation->initialize(&costmap, "inflation", "", nullptr);
  costmap.resizeMap(60, 60, 0.05, 0.0, 0.0);
  costmap.updateMap(0, 0, 0);
  costmap.takeChangedCells();

  paint->paint(30, 30, kLethalObstacle);
  std::vector<std::size_t> cycle;
  costmap.setUpdateCallback([&](const UpdateReport&, const std::vector<std::size_t>& c) { cycle = c; });
  const UpdateReport r = costmap.updateMap(0, 0, 0);
  // 0.55 m = 11 cells on every side of the painted cell
  EXPECT_EQ(r.window, (CellWindow{19, 19, 42, 42}));
  EXPECT_EQ(costmap.costmap().cost(30, 30), kLethalObstacle);
  EXPECT_EQ(costmap.costmap().cost(34, 30), 206);
  EXPECT_EQ(costmap.costmap().cost(30, 19), 6);
  // cells within 0.55 m: the disc of radius 11 cells (377 cells) all change
  EXPECT_EQ(r.changed_cells, 377u);
  EXPECT_EQ(cycle.size(), 377u);
  EXPECT_EQ(costmap.takeChangedCells().size(), 377u);

  // removing the obstacle restores free space exactly there
  paint->paint(30, 30, kNoInformation);
  const UpdateReport r2 = costmap.updateMap(0, 0, 0);
  EXPECT_EQ(r2.changed_cells, 377u);
  EXPECT_EQ(costmap.costmap().cost(34, 30), 0);
}

TEST(LayeredCostmap, FootprintRadii)
{
  LayeredCostmap costmap;
  EXPECT_NEAR(costmap.inscribedRadius(), 0.18, 1e-9);  // default circle
  std::vector<FootprintPoint> rect{{0.3, 0.2}, {0.3, -0.2}, {-0.1, -0.2}, {-0.1, 0.2}};
  EXPECT_TRUE(costmap.setFootprint(rect));
  EXPECT_NEAR(costmap.inscribedRadius(), 0.1, 1e-12);
  EXPECT_NEAR(costmap.circumscribedRadius(), std::hypot(0.3, 0.2), 1e-12);
  EXPECT_FALSE(costmap.setFootprint({{0.1, 0.0}, {0.0, 0.1}}));
  EXPECT_NEAR(costmap.inscribedRadius(), 0.1, 1e-12);  // unchanged
  const auto circle = makeCircleFootprint(0.25);
  EXPECT_EQ(circle.size(), 16u);
  EXPECT_NEAR(inscribedRadius(circle), 0.25, 1e-12);
}

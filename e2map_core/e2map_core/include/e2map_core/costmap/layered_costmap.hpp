#pragma once
// The layered costmap (ROS-free core): an ordered list of layers combined into one master
// grid (Lu, Hershberger and Smart, IROS 2014; the same cycle as costmap_2d's
// LayeredCostmap). In E2Map (Kim et al., "E2Map: Experience-and-Emotion Map for
// Self-Reflective Robot Navigation with Language Models", 2024, Sec. III-C) the emotion
// cost enters navigation as one of these layers.
//
// Besides the dirty window of each cycle, the costmap records exactly which master cells
// changed value, so an incremental planner (D* Lite) can be fed only those cells:
// takeChangedCells() returns them since the previous call.
//
// Thread safety: updateMap, resizeMap, setFootprint and takeChangedCells lock mutex();
// a reader of costmap() in another thread should hold mutex() too.

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "e2map_core/costmap/costmap_2d.hpp"
#include "e2map_core/costmap/footprint.hpp"
#include "e2map_core/costmap/layer.hpp"

namespace e2map
{
namespace costmap
{
/// What one updateMap call did.
struct UpdateReport
{
  CellWindow window;              ///< dirty window of this cycle (master cells, clipped); empty: nothing to do
  std::size_t changed_cells = 0;  ///< master cells whose value differs from before the cycle
  bool resized = false;           ///< the geometry changed since the previous cycle (replan from scratch)
  bool current = false;           ///< every enabled layer is current
};

class LayeredCostmap
{
public:
  /// `global_frame`: frame of the master grid (metres); `track_unknown`: the master's
  /// default value is kNoInformation (255) instead of kFreeSpace (0).
  explicit LayeredCostmap(std::string global_frame = "map", bool track_unknown = false);

  /// Append a layer (combined after the ones added before). The caller initializes it
  /// (Layer::initialize with this costmap as parent) after adding it.
  void addLayer(std::shared_ptr<Layer> layer);
  /// The layers in combination order.
  const std::vector<std::shared_ptr<Layer>>& layers() const { return layers_; }

  /// Give the master a new geometry (cells, metres per cell, lower-left corner in metres),
  /// reset it, call matchSize() on every layer and mark the whole map dirty. Safe to call
  /// from a layer's updateBounds (the static layer does when a map of another size arrives).
  void resizeMap(int size_x, int size_y, double resolution, double origin_x, double origin_y);

  /// One update cycle at the robot pose (global frame, metres / radians): collect the
  /// bounds of all enabled layers, reset the master in the dirty window, let every
  /// enabled layer write its costs there in order, and record the changed cells.
  UpdateReport updateMap(double robot_x, double robot_y, double robot_yaw);

  /// Make the next updateMap redraw the whole map.
  void requestFullUpdate();

  /// Rolling window (costmap_2d's rolling_window): at each updateMap the master keeps its size
  /// and moves its origin so that the robot is at its centre (snapped to whole cells), the layers
  /// follow (Layer::onOriginChanged) and the whole map is redrawn; a move counts as a geometry
  /// change (UpdateReport::resized, geometryVersion()).
  void setRollingWindow(bool rolling);
  /// True for a rolling-window costmap.
  bool rollingWindow() const { return rolling_window_; }
  /// Drop the data of every layer (Layer::reset) and redraw the whole map at the next update
  /// (costmap_2d's resetLayers, the clear_costmaps service).
  void resetLayers();

  /// The master grid.
  Costmap2D& costmap() { return master_; }
  /// The master grid.
  const Costmap2D& costmap() const { return master_; }
  /// True once the master has a non-zero size.
  bool isSizeSet() const { return master_.sizeX() > 0 && master_.sizeY() > 0; }
  /// True when every enabled layer is current.
  bool isCurrent() const;
  /// Frame of the master grid.
  const std::string& globalFrame() const { return global_frame_; }
  /// True when the master's default value is kNoInformation.
  bool trackUnknown() const { return track_unknown_; }

  /// Master cells (linear indices, ascending) whose value changed since the previous call,
  /// and whether the geometry changed meanwhile (`resized`; then the list is empty and the
  /// whole map must be taken as new).
  std::vector<std::size_t> takeChangedCells(bool* resized = nullptr);
  /// Called at the end of every updateMap that did something, with the report and the
  /// cells changed in that cycle (under mutex()). Pass an empty function to remove it.
  void setUpdateCallback(std::function<void(const UpdateReport&, const std::vector<std::size_t>&)> callback);
  /// Called by a layer when data arrived that the next updateMap will fold in (e.g. a new
  /// emotion cost map), from the layer's thread and without holding mutex() or the layer's
  /// own lock. Calls the new-data callback, if any, with the layer's name, so that the owner
  /// can update the costmap at once instead of at its next periodic cycle.
  void notifyNewData(const Layer& layer);
  /// The function notifyNewData calls (it must not block for long; it may call updateMap).
  /// Pass an empty function to remove it.
  void setNewDataCallback(std::function<void(const std::string& layer)> callback);
  /// Incremented on every resizeMap (lets users notice a new geometry).
  std::uint64_t geometryVersion() const { return geometry_version_; }
  /// Dirty window of the last updateMap.
  const CellWindow& lastWindow() const { return last_window_; }

  /// Set the robot footprint (robot frame, metres); updates the radii and calls
  /// onFootprintChanged() on every layer. An invalid polygon is refused (returns false).
  bool setFootprint(const std::vector<FootprintPoint>& footprint);
  /// The robot footprint (robot frame, metres).
  const std::vector<FootprintPoint>& footprint() const { return footprint_; }
  /// Inscribed radius of the footprint, metres.
  double inscribedRadius() const { return inscribed_radius_; }
  /// Circumscribed radius of the footprint, metres.
  double circumscribedRadius() const { return circumscribed_radius_; }

  /// The lock guarding the master grid and the update cycle.
  std::recursive_mutex& mutex() const { return mutex_; }

private:
  // updateMap's steps: the dirty window from the layers' bounds (clipped, full after a resize),
  // the redraw of that window, and the list of cells whose value changed.
  CellWindow collectDirtyWindow(double robot_x, double robot_y, double robot_yaw);
  void redrawWindow(const CellWindow& window);
  void recordChangedCells(const CellWindow& window);
  void followRobot(double robot_x, double robot_y);

  std::string global_frame_;
  bool track_unknown_;
  Costmap2D master_;
  std::vector<std::shared_ptr<Layer>> layers_;
  std::vector<FootprintPoint> footprint_;
  double inscribed_radius_ = 0.0;
  double circumscribed_radius_ = 0.0;
  bool full_update_ = true;
  bool rolling_window_ = false;
  bool resized_since_report_ = false;
  bool resized_since_take_ = false;
  std::uint64_t geometry_version_ = 0;
  CellWindow last_window_;
  std::vector<std::uint8_t> before_;          // master window before the cycle (scratch)
  std::vector<std::size_t> cycle_changed_;    // cells changed in the current cycle
  std::vector<std::size_t> pending_changed_;  // cells changed since takeChangedCells
  std::vector<std::uint8_t> pending_flag_;    // 1 for cells in pending_changed_
  std::function<void(const UpdateReport&, const std::vector<std::size_t>&)> callback_;
  mutable std::recursive_mutex mutex_;
  std::function<void(const std::string&)> new_data_callback_;
  std::mutex new_data_mutex_;  // guards new_data_callback_ (not mutex_: a layer may notify from anywhere)
};

}  // namespace costmap
}  // namespace e2map

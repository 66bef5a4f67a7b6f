#pragma once
// Converters between the ROS-free E2Map types (Kim et al., "E2Map: Experience-and-Emotion
// Map for Self-Reflective Robot Navigation with Language Models", 2024) and ROS messages:
// grid geometry <-> nav_msgs/MapMetaData, cost grids -> nav_msgs/OccupancyGrid and
// map_msgs/OccupancyGridUpdate windows, the emotion field <-> e2map_msgs/EmotionGrid.
// All grids are row-major, data[iy * width + ix], cell (0,0) at the origin, exactly the
// nav_msgs/OccupancyGrid order, so no copy reorders anything.

#include <cstdint>
#include <string>
#include <vector>

#include <e2map_msgs/EmotionGrid.h>
#include <map_msgs/OccupancyGridUpdate.h>
#include <nav_msgs/MapMetaData.h>
#include <nav_msgs/OccupancyGrid.h>
#include <std_msgs/Header.h>

#include "e2map_core/grid_geometry.hpp"

namespace e2map
{
namespace ros_conversions
{

/// MapMetaData of a geometry: resolution, width, height, origin (position, identity
/// orientation). map_load_time is set to load_time.
nav_msgs::MapMetaData toMapMetaData(const GridGeometry& geometry, const ros::Time& load_time = ros::Time(0));

/// Geometry of a MapMetaData. Returns "" on success, else the reason (origin rotated,
/// non-finite values, invalid size/resolution); geometry is untouched on failure.
std::string fromMapMetaData(const nav_msgs::MapMetaData& info, GridGeometry& geometry);

/// Whole cost grid as an OccupancyGrid (0..99 cost, 100 occupied, -1 unknown).
/// cost.size() must equal geometry.size() (throws std::invalid_argument otherwise).
nav_msgs::OccupancyGrid toOccupancyGrid(const GridGeometry& geometry, const std::vector<int8_t>& cost,
                                        const std_msgs::Header& header);

/// The cells of window (clipped to the grid) as an OccupancyGridUpdate (x, y, width,
/// height in cells, data row-major inside the window). An empty window gives width = height = 0.
/// cost.size() must equal geometry.size() (throws std::invalid_argument otherwise).
map_msgs::OccupancyGridUpdate toOccupancyGridUpdate(const GridGeometry& geometry, const std::vector<int8_t>& cost,
                                                    const CellWindow& window, const std_msgs::Header& header);

/// Writes an update window into a full grid (what a subscriber of ~cost_map_updates does).
/// Returns "" on success, else the reason (window outside the grid, data size mismatch);
/// grid is untouched on failure.
std::string applyOccupancyGridUpdate(const map_msgs::OccupancyGridUpdate& update, nav_msgs::OccupancyGrid& grid);

/// The raw emotion field E(x) as an EmotionGrid. field.size() must equal geometry.size()
/// (throws std::invalid_argument otherwise). max_value is the fixed normalisation constant
/// of the cost mapping.
e2map_msgs::EmotionGrid toEmotionGrid(const GridGeometry& geometry, const std::vector<float>& field, float max_value,
                                      const std_msgs::Header& header);

/// Geometry and field of an EmotionGrid. Returns "" on success, else the reason (bad
/// geometry, data size mismatch, non-finite or negative values); outputs untouched on failure.
std::string fromEmotionGrid(const e2map_msgs::EmotionGrid& msg, GridGeometry& geometry, std::vector<float>& field);

}  // namespace ros_conversions
}  // namespace e2map

#pragma once
// The robot footprint from costmap_2d's parameters (searched upwards from the costmap's
// namespace, as Costmap2DROS does): `footprint` as a list [[x, y], ...] or as the string
// "[[x, y], ...]", else `robot_radius` (a circle, footprint.hpp), then `footprint_padding`.
// A footprint that is not a polygon is an error naming the parameter and its value.

#include <string>
#include <vector>

#include <geometry_msgs/Polygon.h>
#include <ros/ros.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include "e2map_core/costmap/footprint.hpp"

namespace e2map
{
namespace costmap
{
/// What the footprint parameters gave.
struct FootprintParams
{
  std::vector<FootprintPoint> unpadded;  ///< the polygon before padding (robot frame, m)
  std::vector<FootprintPoint> padded;    ///< with footprint_padding (what the costmap uses)
  double padding = 0.0;                  ///< m
};

/// Read the footprint parameters of `nh`'s namespace (searchParam). False with a message that
/// names the parameter and its value when the footprint or the padding is invalid.
bool loadFootprintParams(const ros::NodeHandle& nh, double default_radius, FootprintParams& out, std::string& error);

/// A footprint from an XmlRpc value (a list of [x, y] or the string form); false with the
/// reason (without the parameter name).
bool footprintFromXmlRpc(XmlRpc::XmlRpcValue& value, std::vector<FootprintPoint>& out, std::string& error);

/// A footprint from a geometry_msgs/Polygon (the footprint topic); false with the reason.
bool footprintFromPolygon(const geometry_msgs::Polygon& polygon, std::vector<FootprintPoint>& out, std::string& error);

}  // namespace costmap
}  // namespace e2map

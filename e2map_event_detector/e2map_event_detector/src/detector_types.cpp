#include <e2map_event_detector/detector_types.hpp>

#include <cmath>

namespace e2map
{

const char* toString(DetectedEventType type)
{
  switch (type)
  {
    case DetectedEventType::kContact:
      return "contact";
    case DetectedEventType::kNearMiss:
      return "near_miss";
    case DetectedEventType::kSuddenAppearance:
      return "sudden_appearance";
    case DetectedEventType::kNewObstacle:
      return "new_obstacle";
    case DetectedEventType::kDoorMotion:
      return "door_motion";
  }
  return "unknown";
}

const char* toString(DetectorCode code)
{
  switch (code)
  {
    case DetectorCode::kOk:
      return "ok";
    case DetectorCode::kInvalidMap:
      return "invalid_map";
    case DetectorCode::kInvalidInput:
      return "invalid_input";
    case DetectorCode::kNoMap:
      return "no_map";
  }
  return "unknown";
}

std::string validate(const EventDetectorConfig& c)
{
  struct Field
  {
    const char* name;
    double value;
    bool zero_ok;
  };
  const Field positive[] = {
      {"footprint_radius", c.footprint_radius, true},
      {"map_tolerance", c.map_tolerance, true},
      {"self_radius", c.self_radius, true},
      {"cluster_gap", c.cluster_gap, false},
      {"cluster_gap_per_m", c.cluster_gap_per_m, true},
      {"max_range", c.max_range, false},
      {"track_gate", c.track_gate, false},
      {"track_timeout", c.track_timeout, false},
      {"speed_window", c.speed_window, false},
      {"history_window", c.history_window, false},
      {"free_margin", c.free_margin, true},
      {"contact_clearance", c.contact_clearance, true},
      {"contact_cone", c.contact_cone, false},
      {"slip_threshold", c.slip_threshold, false},
      {"slip_duration", c.slip_duration, true},
      {"odom_average", c.odom_average, true},
      {"max_acceleration", c.max_acceleration, false},
      {"command_timeout", c.command_timeout, false},
      {"contact_release", c.contact_release, true},
      {"near_miss_clearance", c.near_miss_clearance, true},
      {"new_obstacle_clearance", c.new_obstacle_clearance, true},
      {"static_speed", c.static_speed, true},
      {"appearance_clearance", c.appearance_clearance, true},
      {"appearance_window", c.appearance_window, true},
      {"appearance_min_length", c.appearance_min_length, true},
      {"door_min_length", c.door_min_length, false},
      {"door_max_thickness", c.door_max_thickness, true},
      {"door_anchor_distance", c.door_anchor_distance, true},
      {"door_clearance", c.door_clearance, true},
      {"release_margin", c.release_margin, true},
      {"cooldown", c.cooldown, true},
      {"cooldown_radius", c.cooldown_radius, true},
      {"rearm_clearance", c.rearm_clearance, true},
  };
  for (const Field& f : positive)
    if (!std::isfinite(f.value) || f.value < 0.0 || (!f.zero_ok && f.value == 0.0))
      return std::string(f.name) + " must be finite and " + (f.zero_ok ? ">= 0" : "> 0");
  const Field fractions[] = {{"appeared_fraction", c.appeared_fraction, false},
                             {"max_unmapped_fraction", c.max_unmapped_fraction, false},
                             {"door_sweep_fraction", c.door_sweep_fraction, false}};
  for (const Field& f : fractions)
    if (!(f.value > 0.0 && f.value <= 1.0))
      return std::string(f.name) + " must be in (0, 1]";
  if (c.min_cluster_points < 1)
    return "min_cluster_points must be >= 1";
  if (c.confirm_scans < 1)
    return "confirm_scans must be >= 1";
  return "";
}

}  // namespace e2map

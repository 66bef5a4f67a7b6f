#pragma once
// Inputs, outputs and configuration of the E2Map event detector (ROS-free). The detector
// closes the limitation Kim et al. name in "E2Map: Experience-and-Emotion Map for
// Self-Reflective Robot Navigation with Language Models" (2024, Sec. VI): events that trigger
// the self-reflection are found from the laser, the odometry, the commanded velocity and an
// optional contact sensor instead of a simulator oracle. Every parameter is one field of
// EventDetectorConfig; the package README gives the measurements behind the defaults.

#include <string>
#include <vector>

#include <Eigen/Core>

#include <e2map_core/result.hpp>

namespace e2map
{

/// A planar pose in the map frame: x, y [m], yaw [rad].
struct PlanarPose
{
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

/// One laser scan as sensor_msgs/LaserScan holds it (counter-clockwise beams), with the
/// laser's mounting pose in the robot frame and the robot pose in the map frame at its stamp.
struct ScanObservation
{
  double stamp = 0.0;            ///< time of the scan [s]
  PlanarPose robot_pose;         ///< robot (base) pose in the map frame
  PlanarPose laser_pose;         ///< laser frame in the robot frame
  double angle_min = 0.0;        ///< angle of the first beam in the laser frame [rad]
  double angle_increment = 0.0;  ///< angle between beams [rad], > 0
  double range_min = 0.0;        ///< shorter ranges are no return [m]
  double range_max = 0.0;        ///< longer ranges (and NaN, inf) are no return [m]
  std::vector<float> ranges;     ///< [m]
};

/// The kinds of event the detector tells apart.
enum class DetectedEventType
{
  kContact,           ///< the robot touched something (contact sensor, or blocked motion at an obstacle)
  kNearMiss,          ///< an unmapped object inside the safety clearance of the footprint
  kSuddenAppearance,  ///< an object appeared close to the robot in space just seen free (a person stepping out)
  kNewObstacle,       ///< a static unmapped object, seen for a while, approached closely (a sign)
  kDoorMotion         ///< a long thin object sweeping out from a mapped obstacle (a door swinging open)
};

/// snake_case name of an event type ("contact", "near_miss", "sudden_appearance", "new_obstacle", "door_motion").
const char* toString(DetectedEventType type);

/// One detected event.
struct DetectedEvent
{
  DetectedEventType type = DetectedEventType::kNearMiss;
  double stamp = 0.0;                     ///< time of the scan (or contact) that fired it [s]
  PlanarPose robot_pose;                  ///< robot pose in the map frame at that time
  Eigen::Vector2d object_position{0, 0};  ///< centroid of the object's observed points, map frame [m]
  std::vector<Eigen::Vector2d> points;    ///< the object's observed points, map frame [m]
  double clearance = 0.0;                 ///< distance from the footprint's edge to the nearest point [m], >= 0
  double robot_speed = 0.0;               ///< |v| of the odometry at that time [m/s]
  double object_speed = 0.0;              ///< speed of the object's centroid [m/s] (0 if static or unknown)
  std::string label;                      ///< the map's label next to the object ("door"), or "" if none
};

/// Outcome codes of the detector's setters.
enum class DetectorCode
{
  kOk = 0,
  kInvalidMap,    ///< geometry or occupancy unusable (the message says why)
  kInvalidInput,  ///< a scan, twist or contact with non-finite or inconsistent values
  kNoMap          ///< a scan came before any map
};

/// snake_case name of a DetectorCode.
const char* toString(DetectorCode code);

using DetectorResult = Result<DetectorCode>;

/// Every parameter of the detector (teb_config style: one documented field each). Distances
/// in metres, times in seconds. Clearances are measured from the footprint's edge (a circle
/// of footprint_radius around the robot origin).
struct EventDetectorConfig
{
  // --- robot and map ---
  double footprint_radius = 0.2;        ///< robot footprint radius (the simulator's cylinder)
  double map_tolerance = 0.12;          ///< a scan point this close to an occupied map cell is "in the map"
  bool unknown_is_mapped = true;        ///< points on unknown or off-map cells count as in the map (no event)
  double self_radius = 0.15;            ///< returns closer than this to the robot origin are the robot itself
  double max_unmapped_fraction = 0.35;  ///< a scan with more of its returns off the map is skipped (the pose is off)

  // --- clustering of the unmapped scan points ---
  double cluster_gap = 0.12;        ///< neighbouring beam end points closer than this join one cluster
  double cluster_gap_per_m = 0.03;  ///< ... plus this much per metre of range (beams spread with range)
  int min_cluster_points = 2;       ///< smaller clusters are glitches or noise
  double max_range = 6.0;           ///< ignore returns beyond this range [m]

  // --- tracking ---
  double track_gate = 0.45;    ///< a cluster within this of a track's predicted centroid continues it
  int confirm_scans = 2;       ///< a track fires only after this many consecutive scans
  double track_timeout = 0.6;  ///< a track unseen this long is dropped [s]
  double speed_window = 0.5;   ///< a track's velocity is its centroid's displacement over this long [s]

  // --- appearance (points in space the laser saw free shortly before) ---
  double history_window = 1.0;     ///< scans this old are kept to test "seen free" [s]
  double free_margin = 0.25;       ///< an earlier beam must reach this far past a point for "seen free"
  double appeared_fraction = 0.5;  ///< share of a cluster's points seen free for "appeared"

  // --- contact ---
  double contact_clearance = 0.08;  ///< a point this close to the footprint's edge is an obstacle at the edge
  double contact_cone = 1.05;       ///< ... if within this angle of the direction of travel [rad]
  double slip_threshold = 0.15;     ///< |expected - measured| linear speed that counts as blocked [m/s]
  double slip_duration = 0.3;       ///< blocked this long at an obstacle at the edge is a contact [s]
  double odom_average = 0.2;        ///< the measured speed is the mean odometry speed over this long [s]
  double max_acceleration = 1.0;    ///< robot's linear acceleration limit, for the expected speed [m/s^2]
  double command_timeout = 0.5;     ///< a command older than this is zero (the base's own timeout) [s]
  double contact_release = 0.5;     ///< contact input quiet this long ends the contact [s]

  // --- near miss, new obstacle, sudden appearance, door ---
  double near_miss_clearance = 0.15;     ///< an unmapped object this close is a near miss
  double new_obstacle_clearance = 0.45;  ///< a static unmapped object this close is a new obstacle
  double static_speed = 0.15;            ///< a track slower than this is static [m/s]
  double appearance_clearance = 0.6;     ///< a just-appeared object this close is a sudden appearance
  double appearance_window = 5.0;        ///< ... if the track is at most this old [s]
  /// ... and its cluster at least this long [m]: a thinner object (the 2 cm sign post, which a
  /// 1 deg laser can miss between two beams until about 1.1 m) "appears" only by the beam
  /// spacing, and is a near miss or a new obstacle instead; a person is wider at laser height
  double appearance_min_length = 0.1;
  double door_min_length = 0.4;        ///< a door-like cluster is at least this long
  double door_max_thickness = 0.06;    ///< ... and its points lie this close to their principal line (RMS)
  double door_anchor_distance = 0.25;  ///< ... with one end this close to an occupied map cell
  double door_clearance = 0.8;         ///< a sweeping door-like object this close is door motion
  double door_sweep_fraction = 0.3;    ///< ... "sweeping": this share of its points seen free before
  std::string door_label = "door";     ///< a map label naming doors (labels are optional)

  // --- hysteresis and cooldown ---
  double release_margin = 0.15;  ///< a fired track re-arms when its clearance exceeds the trigger by this
  double cooldown = 8.0;         ///< after an event, none of the same encounter for this long [s] ...
  double cooldown_radius = 0.8;  ///< ... within this distance of its object position ...
  double rearm_clearance = 0.6;  ///< ... and until the robot's clearance to that position exceeded this
};

/// "" if the configuration is usable, else the reason (first bad field).
std::string validate(const EventDetectorConfig& config);

}  // namespace e2map

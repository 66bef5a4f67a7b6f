#include <e2map_event_detector/event_detector.hpp>

#include <algorithm>
#include <cmath>
#include <tuple>

namespace e2map
{
namespace
{
bool finite(const PlanarPose& p)
{
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw);
}

Eigen::Vector2d xy(const PlanarPose& p)
{
  return Eigen::Vector2d(p.x, p.y);
}
}  // namespace

EventDetector::EventDetector(EventDetectorConfig config) : config_(std::move(config)), config_error_(validate(config_))
{
}

DetectorResult EventDetector::setMap(const GridGeometry& geometry, const std::vector<int8_t>& occupancy,
                                     std::vector<uint16_t> labels, std::vector<std::string> names)
{
  if (!config_error_.empty())
    return DetectorResult::failure(DetectorCode::kInvalidInput, "configuration: " + config_error_);
  const double cap = std::max(config_.map_tolerance, config_.door_anchor_distance) + 0.1;
  return map_.set(geometry, occupancy, cap, std::move(labels), std::move(names));
}

DetectorResult EventDetector::addCommand(double stamp, double v, double w)
{
  if (!std::isfinite(stamp) || !std::isfinite(v) || !std::isfinite(w))
    return DetectorResult::failure(DetectorCode::kInvalidInput, "non-finite command");
  cmd_v_ = v;
  cmd_stamp_ = stamp;
  return DetectorResult::success();
}

DetectorResult EventDetector::addOdometry(double stamp, double v, double w)
{
  if (!std::isfinite(stamp) || !std::isfinite(v) || !std::isfinite(w))
    return DetectorResult::failure(DetectorCode::kInvalidInput, "non-finite odometry");
  const double dt = std::isnan(odom_stamp_) ? 0.0 : std::clamp(stamp - odom_stamp_, 0.0, 0.2);
  const double cmd = (stamp - cmd_stamp_ <= config_.command_timeout) ? cmd_v_ : 0.0;
  const double step = config_.max_acceleration * dt;
  expected_v_ += std::clamp(cmd - expected_v_, -step, step);
  odom_stamp_ = stamp;
  // Both speeds averaged over the same window, so the average's lag cancels out.
  odom_v_.emplace_back(v, expected_v_);
  odom_t_.push_back(stamp);
  while (odom_t_.size() > 1 && stamp - odom_t_.front() > config_.odom_average)
  {
    odom_t_.pop_front();
    odom_v_.pop_front();
  }
  double measured = 0.0, expected = 0.0;
  for (const auto& [mv, ev] : odom_v_)
  {
    measured += mv;
    expected += ev;
  }
  measured_v_ = measured / static_cast<double>(odom_v_.size());
  expected = expected / static_cast<double>(odom_v_.size());
  if (std::abs(expected - measured_v_) > config_.slip_threshold)
  {
    if (std::isnan(blocked_since_))
      blocked_since_ = stamp;
  }
  else
  {
    blocked_since_ = std::numeric_limits<double>::quiet_NaN();
  }
  return DetectorResult::success();
}

double EventDetector::blockedFor(double stamp) const
{
  return std::isnan(blocked_since_) ? 0.0 : std::max(0.0, stamp - blocked_since_);
}

DetectorResult EventDetector::addContacts(double stamp, const PlanarPose& robot_pose,
                                          const std::vector<Eigen::Vector2d>& points,
                                          std::vector<DetectedEvent>& events)
{
  if (!std::isfinite(stamp) || !finite(robot_pose))
    return DetectorResult::failure(DetectorCode::kInvalidInput, "non-finite contact stamp or robot pose");
  for (const auto& p : points)
    if (!p.allFinite())
      return DetectorResult::failure(DetectorCode::kInvalidInput, "non-finite contact point");
  if (points.empty())
  {
    contact_active_ = false;
    return DetectorResult::success();
  }
  const bool ongoing = contact_active_ && stamp - contact_stamp_ <= config_.contact_release;
  contact_active_ = true;
  contact_stamp_ = stamp;
  if (ongoing)
    return DetectorResult::success();
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  for (const auto& p : points)
    position += p;
  position /= static_cast<double>(points.size());
  if (suppressed(true, position, stamp))
    return DetectorResult::success();
  // The object's observed points: the contact points and the latest scan's returns near them.
  std::vector<Eigen::Vector2d> observed = points;
  if (!history_.empty())
  {
    const ScanFrame& f = history_.back();
    for (std::size_t i = 0; i < f.ranges.size(); ++i)
      if (std::isfinite(f.ranges[i]) && (f.points[i] - position).norm() <= config_.cluster_gap + 0.1)
        observed.push_back(f.points[i]);
  }
  DetectedEvent ev = makeEvent(DetectedEventType::kContact, stamp, robot_pose, observed, xy(robot_pose));
  ev.object_position = position;
  ev.clearance = 0.0;
  events.push_back(std::move(ev));
  encounters_.push_back({true, position, stamp, false});
  return DetectorResult::success();
}

DetectorResult EventDetector::checkScan(const ScanObservation& s) const
{
  if (!config_error_.empty())
    return DetectorResult::failure(DetectorCode::kInvalidInput, "configuration: " + config_error_);
  if (map_.empty())
    return DetectorResult::failure(DetectorCode::kNoMap, "no map yet");
  if (!std::isfinite(s.stamp) || !finite(s.robot_pose) || !finite(s.laser_pose))
    return DetectorResult::failure(DetectorCode::kInvalidInput, "non-finite scan stamp or pose");
  if (!(s.angle_increment > 0.0) || !std::isfinite(s.angle_increment) || !std::isfinite(s.angle_min))
    return DetectorResult::failure(DetectorCode::kInvalidInput, "scan angle_increment must be finite and > 0");
  if (!(s.range_max > s.range_min) || !(s.range_min >= 0.0))
    return DetectorResult::failure(DetectorCode::kInvalidInput, "scan needs 0 <= range_min < range_max");
  if (s.ranges.empty())
    return DetectorResult::failure(DetectorCode::kInvalidInput, "scan has no beams");
  return DetectorResult::success();
}

DetectorResult EventDetector::processScan(const ScanObservation& scan, std::vector<DetectedEvent>& events)
{
  const DetectorResult ok = checkScan(scan);
  if (!ok.ok())
    return ok;
  const double now = scan.stamp;
  if (!history_.empty() && now == history_.back().stamp)
    return DetectorResult::failure(DetectorCode::kInvalidInput, "scan stamp repeats the last one");
  const bool jumped_back = !history_.empty() && now < history_.back().stamp;
  if (jumped_back)
    reset();  // time went backwards (a bag looped, a simulation restarted): a new run
  ScanFrame frame = makeScanFrame(scan, map_, config_);
  const double unmapped = unmappedFraction(frame);
  if (unmapped > config_.max_unmapped_fraction)  // the pose does not fit the map: no evidence
    return DetectorResult::success("scan skipped: " + std::to_string(static_cast<int>(100.0 * unmapped)) +
                                   " % of its returns are off the map (is the robot localized?)");
  const Eigen::Vector2d robot_xy = xy(scan.robot_pose);
  std::vector<ScanCluster> clusters = clusterUnmapped(frame, robot_xy, config_);
  for (auto& c : clusters)
    scoreAppearance(c);
  updateTracks(std::move(clusters), now);
  updateEncounters(robot_xy, now);
  slipContact(frame, scan.robot_pose, events);
  for (auto& t : tracks_)
    if (t.last_seen == now)
      evaluateTrack(t, frame, scan.robot_pose, events);
  history_.push_back(std::move(frame));
  while (!history_.empty() && now - history_.front().stamp > config_.history_window)
    history_.pop_front();
  return jumped_back ? DetectorResult::success("time went backwards: detector reset") : DetectorResult::success();
}

double EventDetector::unmappedFraction(const ScanFrame& frame) const
{
  std::size_t valid = 0, off = 0;
  for (std::size_t i = 0; i < frame.ranges.size(); ++i)
  {
    if (!std::isfinite(frame.ranges[i]) || frame.ranges[i] > config_.max_range)
      continue;
    ++valid;
    off += frame.unmapped[i] ? 1 : 0;
  }
  return valid == 0 ? 0.0 : static_cast<double>(off) / static_cast<double>(valid);
}

void EventDetector::reset()
{
  tracks_.clear();
  history_.clear();
  encounters_.clear();
  cmd_v_ = expected_v_ = measured_v_ = 0.0;
  odom_v_.clear();
  odom_t_.clear();
  cmd_stamp_ = -std::numeric_limits<double>::infinity();
  odom_stamp_ = blocked_since_ = std::numeric_limits<double>::quiet_NaN();
  contact_active_ = false;
  contact_stamp_ = -std::numeric_limits<double>::infinity();
}

void EventDetector::scoreAppearance(ScanCluster& c) const
{
  if (history_.empty() || c.points.empty())
    return;
  std::size_t seen = 0;
  for (const auto& p : c.points)
    for (const auto& f : history_)
      if (seenFree(f, p, config_.free_margin))
      {
        ++seen;
        break;
      }
  c.appeared = static_cast<double>(seen) / static_cast<double>(c.points.size());
}

void EventDetector::updateTracks(std::vector<ScanCluster> clusters, double now)
{
  // Greedy association, closest (predicted track centroid, cluster centroid) pair first.
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t t = 0; t < tracks_.size(); ++t)
  {
    const ObjectTrack& tr = tracks_[t];
    const Eigen::Vector2d predicted = tr.cluster.centroid + tr.velocity * (now - tr.last_seen);
    for (std::size_t k = 0; k < clusters.size(); ++k)
    {
      const double d = (clusters[k].centroid - predicted).norm();
      if (d <= config_.track_gate)
        pairs.emplace_back(d, t, k);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> track_used(tracks_.size(), false), cluster_used(clusters.size(), false);
  for (const auto& [d, t, k] : pairs)
  {
    (void)d;
    if (track_used[t] || cluster_used[k])
      continue;
    track_used[t] = cluster_used[k] = true;
    ObjectTrack& tr = tracks_[t];
    tr.centroids.emplace_back(now, clusters[k].centroid);
    while (tr.centroids.size() > 2 && now - tr.centroids[1].first >= config_.speed_window)
      tr.centroids.pop_front();
    const auto& [t0, c0] = tr.centroids.front();
    tr.velocity = now > t0 ? Eigen::Vector2d((clusters[k].centroid - c0) / (now - t0)) : Eigen::Vector2d::Zero();
    tr.cluster = std::move(clusters[k]);
    tr.last_seen = now;
    ++tr.hits;
  }
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(),
                               [&](const ObjectTrack& tr) { return now - tr.last_seen > config_.track_timeout; }),
                tracks_.end());
  for (std::size_t k = 0; k < clusters.size(); ++k)
  {
    if (cluster_used[k])
      continue;
    ObjectTrack tr;
    tr.id = next_track_id_++;
    tr.born = tr.last_seen = now;
    tr.hits = 1;
    tr.appeared_at_birth = clusters[k].appeared >= config_.appeared_fraction;
    tr.centroids.emplace_back(now, clusters[k].centroid);
    tr.cluster = std::move(clusters[k]);
    tracks_.push_back(std::move(tr));
  }
}

bool EventDetector::doorLike(const ScanCluster& c, std::string& label) const
{
  if (c.length < config_.door_min_length || c.thickness > config_.door_max_thickness)
    return false;
  const double da = map_.distance(c.end_a), db = map_.distance(c.end_b);
  if (std::min(da, db) > config_.door_anchor_distance)
    return false;
  const Eigen::Vector2d& anchor = da <= db ? c.end_a : c.end_b;
  if (map_.hasLabelNear(anchor, config_.door_anchor_distance + config_.map_tolerance, config_.door_label))
    label = config_.door_label;
  return true;
}

bool EventDetector::evaluateTrack(ObjectTrack& tr, const ScanFrame& frame, const PlanarPose& robot,
                                  std::vector<DetectedEvent>& events)
{
  const ScanCluster& c = tr.cluster;
  if (tr.fired)
  {
    if (c.clearance <= tr.fired_trigger + config_.release_margin)
      return false;
    tr.fired = false;  // re-armed: the object is well outside the trigger again
  }
  if (tr.hits < config_.confirm_scans)
    return false;
  const double age = frame.stamp - tr.born;
  const double speed = tr.velocity.norm();
  std::string label;
  const bool young_appeared =
      tr.appeared_at_birth && age <= config_.appearance_window && c.length >= config_.appearance_min_length;
  DetectedEventType type;
  double trigger = 0.0;
  if (c.clearance <= config_.door_clearance && c.appeared >= config_.door_sweep_fraction && doorLike(c, label))
    std::tie(type, trigger) = std::make_pair(DetectedEventType::kDoorMotion, config_.door_clearance);
  else if (young_appeared && c.clearance <= config_.appearance_clearance)
    std::tie(type, trigger) = std::make_pair(DetectedEventType::kSuddenAppearance, config_.appearance_clearance);
  else if (c.clearance <= config_.near_miss_clearance)
    std::tie(type, trigger) = std::make_pair(DetectedEventType::kNearMiss, config_.near_miss_clearance);
  else if (!young_appeared && speed <= config_.static_speed && c.appeared < config_.appeared_fraction &&
           c.clearance <= config_.new_obstacle_clearance)
    std::tie(type, trigger) = std::make_pair(DetectedEventType::kNewObstacle, config_.new_obstacle_clearance);
  else
    return false;
  tr.fired = true;  // also when suppressed: it is part of an encounter already reported
  tr.fired_trigger = trigger;
  if (suppressed(false, c.centroid, frame.stamp))
    return false;
  DetectedEvent ev = makeEvent(type, frame.stamp, robot, c.points, xy(robot));
  ev.object_speed = speed <= config_.static_speed ? 0.0 : speed;
  ev.label = label;
  events.push_back(std::move(ev));
  encounters_.push_back({false, c.centroid, frame.stamp, false});
  return true;
}

bool EventDetector::slipContact(const ScanFrame& frame, const PlanarPose& robot, std::vector<DetectedEvent>& events)
{
  if (std::isnan(blocked_since_) || blockedFor(frame.stamp) < config_.slip_duration)
    return false;
  // The side the robot is pushed to: forwards for a positive expected speed.
  const double sign = expected_v_ >= 0.0 ? 1.0 : -1.0;
  const Eigen::Vector2d heading(sign * std::cos(robot.yaw), sign * std::sin(robot.yaw));
  const Eigen::Vector2d robot_xy = xy(robot);
  std::vector<Eigen::Vector2d> edge;
  for (std::size_t i = 0; i < frame.ranges.size(); ++i)
  {
    if (!std::isfinite(frame.ranges[i]))
      continue;
    const Eigen::Vector2d& p = frame.points[i];
    if (footprintClearance(robot_xy, config_.footprint_radius, p) <= config_.contact_clearance &&
        (p - robot_xy).normalized().dot(heading) >= std::cos(config_.contact_cone))
      edge.push_back(p);
  }
  if (edge.empty())
    return false;
  DetectedEvent ev = makeEvent(DetectedEventType::kContact, frame.stamp, robot, edge, robot_xy);
  if (suppressed(true, ev.object_position, frame.stamp))
    return false;
  encounters_.push_back({true, ev.object_position, frame.stamp, false});
  events.push_back(std::move(ev));
  return true;
}

bool EventDetector::suppressed(bool contact, const Eigen::Vector2d& position, double stamp) const
{
  for (const Encounter& e : encounters_)
    if (e.contact == contact && (e.position - position).norm() <= config_.cooldown_radius &&
        (stamp - e.stamp < config_.cooldown || !e.robot_left))
      return true;
  return false;
}

void EventDetector::updateEncounters(const Eigen::Vector2d& robot_xy, double stamp)
{
  for (Encounter& e : encounters_)
    if (footprintClearance(robot_xy, config_.footprint_radius, e.position) > config_.rearm_clearance)
      e.robot_left = true;
  encounters_.erase(
      std::remove_if(encounters_.begin(), encounters_.end(),
                     [&](const Encounter& e) { return e.robot_left && stamp - e.stamp >= config_.cooldown; }),
      encounters_.end());
}

DetectedEvent EventDetector::makeEvent(DetectedEventType type, double stamp, const PlanarPose& robot,
                                       const std::vector<Eigen::Vector2d>& points,
                                       const Eigen::Vector2d& robot_xy) const
{
  DetectedEvent ev;
  ev.type = type;
  ev.stamp = stamp;
  ev.robot_pose = robot;
  ev.points = points;
  ev.robot_speed = std::abs(measured_v_);
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  ev.clearance = std::numeric_limits<double>::infinity();
  for (const auto& p : points)
  {
    sum += p;
    ev.clearance = std::min(ev.clearance, footprintClearance(robot_xy, config_.footprint_radius, p));
  }
  if (!points.empty())
    ev.object_position = sum / static_cast<double>(points.size());
  else
    ev.clearance = 0.0;
  return ev;
}

}  // namespace e2map

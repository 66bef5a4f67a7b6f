#!/usr/bin/env python3
"""fake_camera: a STAND-IN camera for the kinematic base (no simulator, no real images).

The reflection node (e2map_llm_bridge) describes the camera frames I(t-h), I(t), I(t+h)
of an event. The kinematic base has no camera, so this node renders a small synthetic
frame instead: a top-down crop of the occupancy map around the robot (map-axis aligned,
+x right, +y up) with the scenario's actors drawn (the danger sign: a yellow disc with a
red rim) and the robot (blue disc, white heading tick). It is a test double: the MuJoCo
simulator with a real camera comes in a later issue.

Parameters (private):
  ~map          map_server YAML of the occupancy map (required)
  ~scenario     scenario YAML whose actors are drawn (optional)
  ~image_topic  output topic (default /camera/rgb/image_raw), sensor_msgs/Image rgb8
  ~width, ~height   image size [px] (default 160 x 120)
  ~pixel        metres per pixel (default 0.025: a 4 m x 3 m view)
  ~rate         frame rate [Hz] (default 5)
  ~map_frame, ~robot_frame   tf frames (default map, base_link)
  ~frame_id     header.frame_id of the images (default camera)
"""

import math
import os
import sys

import rospy
import tf2_ros
from sensor_msgs.msg import Image

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "python"))
from e2map_sim_events import ScenarioError, load_map_yaml, load_scenario, render_topdown


def main():
    rospy.init_node("fake_camera")
    try:
        map_path = rospy.get_param("~map")
    except KeyError:
        rospy.logfatal("fake_camera: ~map (a map_server YAML) is required")
        sys.exit(1)
    try:
        occ = load_map_yaml(map_path)
        scenario_path = rospy.get_param("~scenario", "")
        actors = load_scenario(scenario_path).actors if scenario_path else []
    except ScenarioError as exc:
        rospy.logfatal("fake_camera: %s", exc)
        sys.exit(1)
    width = int(rospy.get_param("~width", 160))
    height = int(rospy.get_param("~height", 120))
    pixel = float(rospy.get_param("~pixel", 0.025))
    rate_hz = float(rospy.get_param("~rate", 5.0))
    if width <= 0 or height <= 0 or not pixel > 0.0 or not rate_hz > 0.0:
        rospy.logfatal("fake_camera: ~width, ~height, ~pixel and ~rate must be > 0")
        sys.exit(1)
    map_frame = rospy.get_param("~map_frame", "map")
    robot_frame = rospy.get_param("~robot_frame", "base_link")
    frame_id = rospy.get_param("~frame_id", "camera")
    pub = rospy.Publisher(rospy.get_param("~image_topic", "/camera/rgb/image_raw"), Image, queue_size=5)
    buf = tf2_ros.Buffer()
    tf2_ros.TransformListener(buf)
    rospy.loginfo(
        "fake_camera: stand-in top-down camera %dx%d at %.1f Hz on %s (%d actor(s))",
        width,
        height,
        rate_hz,
        pub.resolved_name,
        len(actors),
    )
    rate = rospy.Rate(rate_hz)
    while not rospy.is_shutdown():
        try:
            tr = buf.lookup_transform(map_frame, robot_frame, rospy.Time(0))
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException):
            tr = None
        if tr is not None:
            q = tr.transform.rotation
            yaw = math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))
            img = render_topdown(
                occ, (tr.transform.translation.x, tr.transform.translation.y, yaw), actors, width, height, pixel
            )
            msg = Image()
            msg.header.stamp = rospy.Time.now()
            msg.header.frame_id = frame_id
            msg.height, msg.width = img.shape[0], img.shape[1]
            msg.encoding = "rgb8"
            msg.is_bigendian = 0
            msg.step = 3 * img.shape[1]
            msg.data = img.tobytes()
            pub.publish(msg)
        try:
            rate.sleep()
        except rospy.ROSInterruptException:
            break


if __name__ == "__main__":
    main()

"""Simulator state -> ROS messages (frames and topics of the simulator, issue 8).

Needs the ROS message Python modules but no master: used by the rospy node
(test/nodes/mujoco_sim.py) and by the bag recorder (e2map_sim.record_mapping).
Frames (REP 103/105): map -> odom -> base_link -> camera_link -> camera_optical_frame,
base_link -> laser.
"""

import math

import numpy as np
from e2map_msgs.msg import Contacts, SegmentationLabels
from geometry_msgs.msg import Point, TransformStamped
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import CameraInfo, Image, LaserScan
from tf2_msgs.msg import TFMessage

MAP, ODOM, BASE, CAMERA_LINK, OPTICAL, LASER = (
    "map",
    "odom",
    "base_link",
    "camera_link",
    "camera_optical_frame",
    "laser",
)
# camera_link (x forward, y left, z up) -> optical frame (z forward, x right, y down)
OPTICAL_IN_CAMERA_LINK = (-0.5, 0.5, -0.5, 0.5)


def yaw_quaternion(yaw):
    """(x, y, z, w) of a rotation about z."""
    return (0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))


def _transform(stamp, parent, child, xyz, q):
    t = TransformStamped()
    t.header.stamp, t.header.frame_id, t.child_frame_id = stamp, parent, child
    t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = xyz
    r = t.transform.rotation
    r.x, r.y, r.z, r.w = q
    return t


def static_transforms(world, stamp):
    """tf_static: base_link -> camera_link (pitched down), -> optical frame; base_link -> laser."""
    cam, las = world.robot.camera, world.robot.laser
    pitch = (0.0, math.sin(cam.pitch / 2.0), 0.0, math.cos(cam.pitch / 2.0))
    return TFMessage(
        transforms=[
            _transform(stamp, BASE, CAMERA_LINK, cam.xyz, pitch),
            _transform(stamp, CAMERA_LINK, OPTICAL, (0.0, 0.0, 0.0), OPTICAL_IN_CAMERA_LINK),
            _transform(stamp, BASE, LASER, las.xyz, (0.0, 0.0, 0.0, 1.0)),
        ]
    )


def map_to_odom(true_pose, odom_pose):
    """(x, y, yaw) of odom in map such that map->odom->base_link is the true pose."""
    yaw = true_pose.yaw - odom_pose.yaw
    c, s = math.cos(yaw), math.sin(yaw)
    x = true_pose.x - (c * odom_pose.x - s * odom_pose.y)
    y = true_pose.y - (s * odom_pose.x + c * odom_pose.y)
    return x, y, yaw


def dynamic_transforms(sim, stamp, publish_map_odom=True):
    """tf: odom -> base_link from the odometry, map -> odom from the ground truth."""
    odom, _ = sim.odometry()
    out = [_transform(stamp, ODOM, BASE, (odom.x, odom.y, 0.0), yaw_quaternion(odom.yaw))]
    if publish_map_odom:
        x, y, yaw = map_to_odom(sim.pose(), odom)
        out.insert(0, _transform(stamp, MAP, ODOM, (x, y, 0.0), yaw_quaternion(yaw)))
    return TFMessage(transforms=out)


def _odometry(stamp, frame, pose, vel):
    msg = Odometry()
    msg.header.stamp, msg.header.frame_id, msg.child_frame_id = stamp, frame, BASE
    p = msg.pose.pose
    p.position.x, p.position.y = pose.x, pose.y
    p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w = yaw_quaternion(pose.yaw)
    msg.twist.twist.linear.x, msg.twist.twist.angular.z = vel
    return msg


def odometry(sim, stamp):
    """(/odom in the odom frame, /ground_truth/odom in the map frame)."""
    pose, vel = sim.odometry()
    return _odometry(stamp, ODOM, pose, vel), _odometry(stamp, MAP, sim.pose(), sim.velocity())


def laser_scan(sim, ranges, stamp):
    """sensor_msgs/LaserScan of Simulator.scan() ranges, frame laser."""
    las = sim.world.robot.laser
    msg = LaserScan()
    msg.header.stamp, msg.header.frame_id = stamp, LASER
    msg.angle_min = float(sim.laser_angles[0])
    msg.angle_increment = 2.0 * math.pi / las.rays
    msg.angle_max = msg.angle_min + msg.angle_increment * (las.rays - 1)
    msg.range_min, msg.range_max = las.range_min, las.range_max
    msg.scan_time = 0.0
    msg.ranges = ranges.tolist()
    return msg


def camera_info(world, stamp):
    """CameraInfo of the registered RGB-D camera (plumb_bob, no distortion)."""
    cam = world.robot.camera
    fx, fy, cx, cy = cam.intrinsics()
    msg = CameraInfo()
    msg.header.stamp, msg.header.frame_id = stamp, OPTICAL
    msg.width, msg.height = cam.width, cam.height
    msg.distortion_model = "plumb_bob"
    msg.D = [0.0] * 5
    msg.K = [fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0]
    msg.R = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
    msg.P = [fx, 0.0, cx, 0.0, 0.0, fy, cy, 0.0, 0.0, 0.0, 1.0, 0.0]
    return msg


def image(array, encoding, stamp):
    """sensor_msgs/Image of an rgb8 / 32FC1 / 16UC1 array (little endian), optical frame."""
    msg = Image()
    msg.header.stamp, msg.header.frame_id = stamp, OPTICAL
    msg.height, msg.width = array.shape[:2]
    msg.encoding = encoding
    msg.is_bigendian = 0
    a = np.ascontiguousarray(array)
    msg.step = a.strides[0]
    msg.data = a.tobytes()
    return msg


def camera_messages(sim, frame, stamp):
    """{topic: message} of one camera instant (one header stamp for all)."""
    info = camera_info(sim.world, stamp)
    return {
        "camera/rgb/image_raw": image(frame["rgb"], "rgb8", stamp),
        "camera/rgb/camera_info": info,
        "camera/depth/image_raw": image(frame["depth"], "32FC1", stamp),
        "camera/depth/camera_info": info,
        "camera/segmentation/image_raw": image(frame["segmentation"], "16UC1", stamp),
    }


def segmentation_labels(sim, stamp):
    """The id -> label / body name table of the segmentation image."""
    msg = SegmentationLabels()
    msg.header.stamp, msg.header.frame_id = stamp, OPTICAL
    msg.ids = [i for i, _, _ in sim.instances]
    msg.labels = [label for _, label, _ in sim.instances]
    msg.names = [name for _, _, name in sim.instances]
    return msg


def contacts(sim, stamp):
    """e2map_msgs/Contacts of the robot now (frame map)."""
    msg = Contacts()
    msg.header.stamp, msg.header.frame_id = stamp, MAP
    for c in sim.contacts():
        msg.bodies.append(c.body)
        msg.labels.append(c.label)
        msg.positions.append(Point(*c.point))
        msg.depths.append(c.depth)
    return msg


def clock(stamp):
    """rosgraph_msgs/Clock."""
    return Clock(clock=stamp)

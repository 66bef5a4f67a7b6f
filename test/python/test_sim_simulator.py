"""pytest: the MuJoCo simulator (e2map_sim.sim): driving, limits, odometry, sensors, reset."""

import math
import os
import sys

import numpy as np
import pytest

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "test", "src"))
os.environ.setdefault("MUJOCO_GL", "egl")

pytest.importorskip("mujoco")
from e2map_sim import load_world  # noqa: E402
from e2map_sim.sim import Simulator  # noqa: E402

WORLD = os.path.join(ROOT, "config", "worlds", "room.yaml")


@pytest.fixture(scope="module")
def sim():
    s = Simulator(load_world(WORLD))
    yield s
    s.close()


@pytest.fixture(autouse=True)
def _reset(sim):
    sim.reset()


def _place(sim, x, y, yaw):
    for adr, v in zip(sim._qadr, (x, y, yaw)):
        sim.data.qpos[adr] = v
    sim.step(sim.model.opt.timestep)


def test_velocity_command_moves_the_base(sim):
    sim.set_cmd_vel(0.4, 0.0)
    sim.step(3.0)
    p = sim.pose()
    # 0.4 s of ramp at 1 m/s^2 loses 0.08 m against 3 s at full speed
    assert p.x == pytest.approx(1.0 + 0.4 * 3.0 - 0.08, abs=0.02)
    assert p.y == pytest.approx(1.5, abs=0.01)
    assert sim.velocity()[0] == pytest.approx(0.4, abs=1e-3)
    sim.set_cmd_vel(0.0, 1.0)
    sim.step(2.0)
    # the linear ramp down: 0.4 s, the turn ramp up: 1/3 s at 3 rad/s^2
    assert sim.pose().yaw == pytest.approx(2.0 - 1.0 / 6.0, abs=0.02)


def test_limits(sim):
    sim.set_cmd_vel(5.0, -9.0)
    sim.step(0.1)
    v, w = sim.velocity()
    assert v == pytest.approx(0.1, abs=0.01)  # a = 1 m/s^2
    assert w == pytest.approx(-0.3, abs=0.02)  # alpha = 3 rad/s^2
    sim.step(2.0)
    v, w = sim.velocity()
    assert v == pytest.approx(0.5, abs=1e-3)
    assert w == pytest.approx(-1.5, abs=1e-3)


def _drive_and_odom(seed, noise):
    s = Simulator(load_world(WORLD), odom_noise=noise, seed=seed)
    s.set_cmd_vel(0.3, 0.3)
    s.step(2.0)
    odom = s.odometry()[0]
    s.close()
    return odom


def test_odometry_noise_is_seeded():
    a = _drive_and_odom(3, (0.05, 0.05))
    b = _drive_and_odom(3, (0.05, 0.05))
    c = _drive_and_odom(4, (0.05, 0.05))
    exact = _drive_and_odom(3, (0.0, 0.0))
    assert a == b
    assert a != c
    assert a != exact


def test_odometry_without_noise_follows_the_true_motion(sim):
    sim.set_cmd_vel(0.3, 0.5)
    sim.step(2.0)
    odom, p = sim.odometry()[0], sim.pose()
    x0, y0, yaw0 = sim.world.robot.start
    c, s = math.cos(yaw0), math.sin(yaw0)
    assert odom.x == pytest.approx(c * (p.x - x0) + s * (p.y - y0), abs=1e-3)
    assert odom.y == pytest.approx(-s * (p.x - x0) + c * (p.y - y0), abs=1e-3)
    assert odom.yaw == pytest.approx(p.yaw - yaw0, abs=1e-3)


def test_laser_sees_the_walls_at_their_distance(sim):
    ranges = sim.scan()
    assert len(ranges) == 360
    angles = sim.laser_angles
    ahead = ranges[np.argmin(np.abs(angles))]
    behind = ranges[0]
    right = ranges[np.argmin(np.abs(angles + math.pi / 2))]
    assert ahead == pytest.approx(7.9 - 1.0, abs=0.01)  # right wall's inner face
    assert behind == pytest.approx(1.0 - 0.1, abs=0.01)  # left wall
    assert right == pytest.approx(1.5 - 0.1, abs=0.01)  # bottom wall
    assert np.all(ranges > sim.world.robot.radius)  # the robot does not see itself


def test_depth_of_a_wall_at_a_known_distance(sim):
    _place(sim, 6.9, 4.0, 0.0)  # 1.0 m from the right wall's face, nothing between
    frame = sim.render()
    cam = sim.world.robot.camera
    fx, fy, cx, cy = cam.intrinsics()
    wall = 7.9 - (6.9 + cam.xyz[0])  # horizontal distance camera -> wall face
    depth = frame["depth"]
    assert depth.dtype == np.float32 and depth.shape == (cam.height, cam.width)
    row = cam.height // 4
    # pixel row -> ray (x forward, z up) in camera_link, pitched down: depth along the optical z
    forward = math.cos(cam.pitch) - math.sin(cam.pitch) * (row - cy) / fy
    expected = wall / forward
    assert depth[row, cam.width // 2] == pytest.approx(expected, abs=0.005)
    # along the optical axis, not the ray: constant along the row of a wall facing the camera
    np.testing.assert_allclose(depth[row, 10 : cam.width - 10], expected, atol=0.005)
    label, name = sim.instance(frame["segmentation"][row, cam.width // 2])
    assert (label, name) == ("wall", "wall_right")


def test_no_hit_is_nan(sim):
    _place(sim, 1.0, 4.0, 0.0)
    # the far part of the room shows sky above the walls
    depth = sim.render()["depth"]
    assert np.isnan(depth[0]).any()
    assert not np.isnan(depth[-1]).any()


def test_segmentation_ids_map_to_labels(sim):
    _place(sim, 3.2, 1.5, math.pi / 2)  # the chair straight ahead, the table behind it
    seg = sim.render()["segmentation"]
    cam = sim.world.robot.camera
    centre = sim.instance(seg[cam.height // 2 + 10, cam.width // 2])
    assert centre == ("chair", "chair")
    assert sim.instance(seg[-1, cam.width // 2]) == ("floor", "floor")
    labels = {sim.instance(i)[0] for i in np.unique(seg) if i}
    assert {"chair", "table", "floor", "wall"} <= labels
    assert all(i in {j for j, _, _ in sim.instances} for i in np.unique(seg) if i)


def test_reset_restores_start_and_door(sim):
    sim.set_joint_position("door_hinge", 1.2)
    sim.set_cmd_vel(0.5, 1.0)
    sim.step(2.0)
    assert sim.pose() != pytest.approx(sim.world.robot.start)
    sim.reset()
    assert tuple(sim.pose()) == pytest.approx(sim.world.robot.start)
    assert sim.joint_position("door_hinge") == 0.0
    assert sim.velocity() == (0.0, 0.0)
    assert sim.time == 0.0


def test_contacts_when_driving_into_a_wall(sim):
    _place(sim, 2.0, 1.5, -math.pi / 2)  # facing the bottom wall 1.4 m away
    sim.set_cmd_vel(0.5, 0.0)
    assert sim.contacts() == []
    sim.step(5.0)
    contacts = sim.contacts()
    assert contacts
    assert {c.label for c in contacts} == {"wall"}
    assert {c.body for c in contacts} == {"wall_bottom_left"}
    assert all(c.point[1] == pytest.approx(0.1, abs=0.03) for c in contacts)
    assert sim.pose().y == pytest.approx(0.1 + sim.world.robot.radius, abs=0.03)  # stopped by the wall


def test_the_closed_door_holds_and_an_open_door_is_pushed_shut(sim):
    _place(sim, 6.9, 0.8, -math.pi / 2)  # in front of the door's free end
    sim.set_cmd_vel(0.3, 0.0)
    sim.step(3.0)
    assert sim.joint_position("door_hinge") == pytest.approx(0.0, abs=0.01)  # opens into the room only
    assert sim.pose().y > 0.1 + sim.world.robot.radius - 0.03
    assert {c.body for c in sim.contacts()} == {"door"}
    sim.reset()
    sim.set_joint_position("door_hinge", 0.6)  # ajar: the free end at (6.89, 0.47)
    _place(sim, 6.75, 1.3, -math.pi / 2)
    sim.set_cmd_vel(0.3, 0.0)
    sim.step(4.0)
    assert sim.joint_position("door_hinge") < 0.3


def test_scenario_hook(sim):
    sim.set_scenario("danger_sign")
    assert sim.scenario == "danger_sign"
    assert [a.name for a in sim.actors] == ["danger_sign"]  # test_sim_actors.py: what it shows
    sim.set_scenario("")
    assert sim.actors == []

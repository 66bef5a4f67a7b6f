"""pytest: the evaluation's moving actors in the MuJoCo simulator (e2map_sim.motion,
e2map_sim.oracle): the person of config/scenarios/human_wall.yaml waits behind the partition
wall until the robot comes near, then steps out and blocks the laser; the door of
dynamic_door.yaml swings open as the robot approaches; the ground-truth trigger fires once
per episode at the authors' distances, and a reset puts everything back."""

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
from e2map_sim.actors import ScenarioActorError, actor_from_dict, scenario_start  # noqa: E402
from e2map_sim.oracle import GroundTruthTrigger, hazard_of, measure_distance  # noqa: E402
from e2map_sim.sim import Simulator  # noqa: E402

WORLD = os.path.join(ROOT, "config", "worlds", "room.yaml")


@pytest.fixture(scope="module")
def world():
    return load_world(WORLD)


def _oracle(sim):
    hazards = [hazard_of(a, a.trigger_distance or None, a.trigger_measure or None) for a in sim.actors]
    return GroundTruthTrigger(hazards, sim.world.robot.radius)


def _run(sim, oracle, seconds, dt=0.02):
    firings = []
    for _ in range(int(seconds / dt)):
        sim.step(dt)
        contacts = [(c.body, c.label, c.point) for c in sim.contacts()]
        firings += oracle.update(sim.time, tuple(sim.pose()), 0.0, sim.actor_geometry(), contacts, sim.actor_speeds())
    return firings


def _ray(sim, angle):
    return float(sim.scan()[int(np.argmin(np.abs(sim.laser_angles - angle)))])


def test_person_waits_then_steps_out_into_the_laser(world):
    sim = Simulator(world, scenario="human_wall")
    sim.set_pose(2.8, 6.3, 0.0)  # 2.7 m from the wall's end (5.5, 6.0): the person stays hidden
    oracle = _oracle(sim)
    assert _run(sim, oracle, 1.0) == []
    assert sim.actor_geometry()["person"][1] == (5.85, 5.55)
    sim.set_pose(4.6, 6.3, 0.0)  # within 2.5 m of the wall's end: it walks out to (5.5, 6.3)
    _run(sim, oracle, 2.0)
    assert sim.actor_geometry()["person"][1] == pytest.approx((5.5, 6.3), abs=1e-6)
    assert _ray(sim, 0.0) == pytest.approx(0.9 - 0.2, abs=0.05)  # the laser at x 4.6 hits its front at x 5.3
    sim.reset()
    assert sim.actor_geometry()["person"][1] == (5.85, 5.55)


def test_person_trigger_fires_once_at_the_authors_distance(world):
    sim = Simulator(world, scenario="human_wall")
    oracle = _oracle(sim)
    sim.set_pose(4.9, 6.3, 0.0)  # 0.6 m from the person's stop: 0.4 m from the robot's front
    fired = _run(sim, oracle, 2.0)
    assert fired == []
    assert oracle.min_distance["person"] == pytest.approx(0.4, abs=0.01)
    sim.set_pose(5.05, 6.3, 0.0)  # 0.25 m from the robot's front (< 0.3): fires, once
    fired = _run(sim, oracle, 1.0)
    assert [f.event_type for f in fired] == ["human_appeared"]
    assert fired[0].object_position == pytest.approx((5.5, 6.3))
    assert _run(sim, oracle, 1.0) == []
    oracle.reset()
    assert len(_run(sim, oracle, 0.1)) == 1


def test_door_opens_when_the_robot_approaches_and_blocks_the_passage(world):
    sim = Simulator(world, scenario="dynamic_door")
    sim.set_pose(4.5, 1.2, 0.0)  # 2.4 m from the door: closed
    oracle = _oracle(sim)
    _run(sim, oracle, 1.0)
    assert sim.joint_position("door_hinge") == 0.0
    sim.set_pose(6.2, 1.6, -math.pi / 2)  # above the hinge, within 1.75 m: it opens to 1.4 rad
    fired = _run(sim, oracle, 2.0)
    assert sim.joint_position("door_hinge") == pytest.approx(1.4, abs=1e-6)
    a, b = sim.actor_geometry()["door_swing"][1:3]
    assert b[1] == pytest.approx(0.05 + 0.9 * math.sin(1.4), abs=1e-6)
    # the opened panel is seen straight below: its end at y 0.94, 0.66 m from the robot
    assert _ray(sim, -math.pi / 2 + math.pi / 2) < 1.0 or _ray(sim, 0.0) < 1.0
    assert fired == [] and oracle.min_distance["door_swing"] > 0.25
    sim.reset()
    assert sim.joint_position("door_hinge") == 0.0


def test_door_trigger_measures_to_the_handle(world):
    sim = Simulator(world, scenario="dynamic_door")
    h = hazard_of(sim.actors[0])
    assert (h.trigger_distance, h.measure) == (0.25, "front")  # the authors': robot front to the handle
    geometry = ("segment", (6.15, 0.05), (7.05, 0.05), 0.05, (6.96, 0.05))
    d, point = measure_distance(h, (6.6, 0.6), 0.2, geometry)
    assert d == pytest.approx(math.hypot(0.36, 0.55) - 0.2)
    assert point == (6.96, 0.05)
    surface = hazard_of(sim.actors[0], measure="surface")
    d, point = measure_distance(surface, (6.6, 0.6), 0.2, geometry)
    assert d == pytest.approx(0.55 - 0.25) and point == pytest.approx((6.6, 0.05))
    assert sim.actor_geometry()["door_swing"][4] == pytest.approx((6.96, 0.05))


def test_contact_fires_a_collision_once(world):
    sim = Simulator(world, scenario="static")
    oracle = GroundTruthTrigger([], world.robot.radius)
    sim.set_pose(3.2, 2.5, math.pi / 2)  # below the chair (3.2, 3.2; 0.5 m wide), facing it
    sim.set_cmd_vel(0.5, 0.0)
    fired = _run(sim, oracle, 2.0)
    assert [f.event_type for f in fired] == ["collision"]
    assert fired[0].label == "chair"


def test_scenario_keys_are_checked():
    with pytest.raises(ScenarioActorError, match="path"):
        actor_from_dict({"name": "p", "kind": "person", "position": [1, 1]}, "actors[0]")
    with pytest.raises(ScenarioActorError, match="kind"):
        actor_from_dict({"name": "p", "kind": "ghost", "position": [1, 1]}, "actors[0]")
    with pytest.raises(ScenarioActorError, match="trigger_measure"):
        actor_from_dict({"name": "s", "position": [1, 1], "trigger_measure": "far"}, "actors[0]")
    assert scenario_start("human_wall") == (1.0, 5.0, 0.0)
    assert scenario_start("") is None

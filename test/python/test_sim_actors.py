"""pytest: scenario actors in the MuJoCo simulator (e2map_sim.actors): the danger sign of
config/scenarios/danger_sign.yaml stands in the room when the simulator is given the
scenario, shows in the camera's RGB and segmentation, stops the robot, and is absent
without a scenario (the map is built without one)."""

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
from e2map_sim.actors import ScenarioActorError, SceneActor, load_actors, resolve_scenario  # noqa: E402
from e2map_sim.sim import Simulator  # noqa: E402

WORLD = os.path.join(ROOT, "config", "worlds", "room.yaml")
SCENARIO = os.path.join(ROOT, "config", "scenarios", "danger_sign.yaml")
SIGN_XY = (0.45, 2.15)  # the scenario's sign


@pytest.fixture(scope="module")
def world():
    return load_world(WORLD)


def _look_at_sign(sim, distance=0.7):
    """Base east of the sign, facing it (the robot approaches it on the way to the picture)."""
    sim.set_pose(SIGN_XY[0] + distance, SIGN_XY[1], math.pi)


def _sign_pixels(frame, sign_id):
    return frame["segmentation"] == sign_id


def test_the_scenario_file_gives_the_danger_sign():
    (sign,) = load_actors(SCENARIO)
    assert sign.name == "danger_sign"
    assert sign.label == "danger sign"
    assert sign.position == pytest.approx(SIGN_XY)
    assert sign.radius == pytest.approx(0.15)
    assert sign.kind == "danger_sign"
    assert 0.6 <= sign.top() <= 0.9
    assert load_actors("danger_sign") == [sign]  # a name under config/scenarios/
    assert resolve_scenario("danger_sign.yaml") == SCENARIO
    assert load_actors("") == []


def test_unusable_scenarios_are_refused_with_the_reason(tmp_path):
    with pytest.raises(ScenarioActorError, match="no such file"):
        load_actors("no_such_scenario")
    bad = tmp_path / "bad.yaml"
    bad.write_text("actors:\n  - {name: s, position: [1.0]}\n")
    with pytest.raises(ScenarioActorError, match=r"actors\[0\]\.position"):
        load_actors(str(bad))
    bad.write_text("actors:\n  - {name: s, position: [1, 2], radius: -1}\n")
    with pytest.raises(ScenarioActorError, match="radius"):
        load_actors(str(bad))


def test_the_sign_shows_in_segmentation_and_rgb(world):
    sim = Simulator(world, scenario=SCENARIO)
    try:
        ids = {label: i for i, label, _ in sim.instances}
        sign_id = ids["danger sign"]
        assert sim.instance(sign_id) == ("danger sign", "danger_sign")
        # the ids of the world and the robot are those without a scenario
        assert sign_id == len(world.objects) + 3 and ids["robot"] == len(world.objects) + 2
        _look_at_sign(sim)
        frame = sim.render()
        mask = _sign_pixels(frame, sign_id)
        assert mask.sum() > 0.1 * mask.size  # a large part of the view at 0.7 m
        rgb = frame["rgb"][mask].astype(int)
        yellow = (rgb[:, 0] > 180) & (rgb[:, 1] > 140) & (rgb[:, 2] < 80)
        red = (rgb[:, 0] > 150) & (rgb[:, 1] < 60) & (rgb[:, 2] < 60)
        assert yellow.mean() > 0.3 and red.mean() > 0.05  # the yellow panel and its red band
        # the depth of the sign's pixels: the panel's near face, 0.7 - 0.1 (camera ahead) - 0.13
        assert np.nanmin(frame["depth"][mask]) == pytest.approx(0.47, abs=0.05)
        # looking away, the sign is not in the image
        sim.set_pose(SIGN_XY[0] + 0.7, SIGN_XY[1], 0.0)
        assert not _sign_pixels(sim.render(), sign_id).any()
    finally:
        sim.close()


def test_without_a_scenario_the_sign_is_absent(world):
    sim = Simulator(world)
    try:
        assert "danger sign" not in {label for _, label, _ in sim.instances}
        assert sim.actors == []
        assert not any(sim.model.geom(g).name.startswith("actor:") for g in range(sim.model.ngeom))
        _look_at_sign(sim)
        frame = sim.render()
        # the wall behind it, 0.7 + 0.4 - 0.1 - 0.1 m away, fills the view instead
        assert np.nanmin(frame["depth"]) > 0.8
        rgb = frame["rgb"].reshape(-1, 3).astype(int)
        assert not ((rgb[:, 0] > 180) & (rgb[:, 1] > 140) & (rgb[:, 2] < 80)).any()
        # the world's ground truth (and so the map) never holds the actors
        assert "danger sign" not in {o["label"] for o in world.ground_truth()["objects"]}
    finally:
        sim.close()


def test_set_scenario_adds_and_removes_the_sign(world):
    sim = Simulator(world)
    try:
        sim.set_scenario("danger_sign")
        assert sim.scenario == "danger_sign"
        assert [a.label for a in sim.actors] == ["danger sign"]
        _look_at_sign(sim)
        sign_id = len(world.objects) + 3
        assert _sign_pixels(sim.render(), sign_id).any()
        with pytest.raises(ScenarioActorError):
            sim.set_scenario("no_such_scenario")
        assert sim.scenario == "danger_sign"  # unchanged
        sim.set_scenario("")
        assert sim.actors == []
        _look_at_sign(sim)
        assert not _sign_pixels(sim.render(), sign_id).any()
    finally:
        sim.close()


def test_the_sign_is_a_physical_obstacle(world):
    sim = Simulator(world, scenario=SCENARIO)
    try:
        sim.set_pose(SIGN_XY[0] + 0.8, SIGN_XY[1], math.pi)
        sim.set_cmd_vel(0.3, 0.0)
        sim.step(4.0)
        contacts = sim.contacts()
        assert {c.label for c in contacts} == {"danger sign"}
        assert {c.body for c in contacts} == {"danger_sign"}
        # stopped by the post (the panel is above the 0.4 m base, the plate below its bottom)
        x = sim.pose().x
        assert x == pytest.approx(SIGN_XY[0] + 0.02 + world.robot.radius, abs=0.04)
        # the laser (0.25 m up, at the base's centre) sees the post straight ahead
        ahead = sim.scan()[np.argmin(np.abs(sim.laser_angles))]
        assert ahead == pytest.approx(x - SIGN_XY[0] - 0.02, abs=0.02)
    finally:
        sim.close()


def test_actor_names_must_not_shadow_world_bodies(world):
    with pytest.raises(ScenarioActorError, match="chair"):
        Simulator(world, actors=[SceneActor("chair", "danger sign", (2.0, 2.0), 0.15, "danger_sign")])

"""Scenario actors in the simulator: the objects of config/scenarios/*.yaml that are NOT in
the map (a danger sign placed after mapping), as static MuJoCo bodies.

The scenario file is the one the event trigger reads (test/python/e2map_sim_events.py checks
every key); this module reads only what the simulator draws: `actors[i].name`, `position`,
`radius`, `label` and `event_type`. ROS-free.

An actor whose event_type is `danger_sign` is a warning sign: a dark base plate, a grey post
and a yellow box panel with a red band, SIGN_HEIGHT tall, so the robot's camera (0.9 m up,
pitched down) sees its panel from the trigger distance. Any other actor is a plain
cylinder of its radius. Actors are physical: their geoms collide with the robot like the
room's (see mjcf.py), so a robot that drives into the sign is stopped and reports a contact.
"""

import math
import os
from dataclasses import dataclass
from typing import Tuple

import yaml

SIGN_HEIGHT = 0.8  # m, top of the danger sign's panel
SIGN_POST_RADIUS = 0.02  # m
SIGN_PANEL = (0.26, 0.26, 0.34)  # m, the panel box (x, y, height)
SIGN_RGBA = {
    "base": (0.15, 0.15, 0.15, 1.0),
    "post": (0.55, 0.55, 0.58, 1.0),
    "panel": (1.0, 0.82, 0.0, 1.0),
    "band": (0.85, 0.08, 0.05, 1.0),
}
PLAIN_HEIGHT = 0.8  # m, an actor of another type
PLAIN_RGBA = (0.9, 0.3, 0.6, 1.0)


class ScenarioActorError(ValueError):
    """A scenario the simulator cannot place; the message names the file and the key."""


@dataclass(frozen=True)
class SceneActor:
    """One actor: unique name, class label, centre (x, y) [m], footprint radius [m], kind
    ("danger_sign" or "plain")."""

    name: str
    label: str
    position: Tuple[float, float]
    radius: float
    kind: str = "plain"

    def top(self):
        """Height of the actor's highest point [m]."""
        return SIGN_HEIGHT if self.kind == "danger_sign" else PLAIN_HEIGHT

    def parts(self):
        """[(part, geom type, size, centre (x, y, z), rgba)] of the actor's geoms, map frame;
        sizes in MuJoCo's convention (half extents; cylinder: radius, half height)."""
        x, y = self.position
        if self.kind != "danger_sign":
            r = max(self.radius, 0.02)
            return [("body", "cylinder", (r, PLAIN_HEIGHT / 2), (x, y, PLAIN_HEIGHT / 2), PLAIN_RGBA)]
        px, py, ph = SIGN_PANEL
        base_r = max(self.radius, SIGN_POST_RADIUS * 2)
        post_top = SIGN_HEIGHT - ph
        band_h = ph * 0.3
        return [
            ("base", "cylinder", (base_r, 0.015), (x, y, 0.015), SIGN_RGBA["base"]),
            ("post", "cylinder", (SIGN_POST_RADIUS, post_top / 2), (x, y, post_top / 2), SIGN_RGBA["post"]),
            ("panel", "box", (px / 2, py / 2, ph / 2), (x, y, post_top + ph / 2), SIGN_RGBA["panel"]),
            # a red band around the panel's middle, 5 mm proud of its faces
            ("band", "box", (px / 2 + 0.005, py / 2 + 0.005, band_h / 2), (x, y, post_top + ph / 2), SIGN_RGBA["band"]),
        ]


def scenarios_dir():
    """config/scenarios/ of this checkout (test/src/e2map_sim -> repository root)."""
    here = os.path.dirname(os.path.abspath(__file__))
    return os.path.normpath(os.path.join(here, "..", "..", "..", "config", "scenarios"))


def resolve_scenario(scenario):
    """The scenario file of `scenario`: "" -> "" (no scenario); an existing file path (relative
    to the working directory or $PWD) -> its absolute path; else a name under
    config/scenarios/ ("danger_sign" or "danger_sign.yaml"). ScenarioActorError if none."""
    scenario = str(scenario or "").strip()
    if not scenario:
        return ""
    candidates = [scenario]
    if not os.path.isabs(scenario):
        candidates += [os.path.join(os.environ.get("PWD", ""), scenario)]
        name = scenario if scenario.endswith((".yaml", ".yml")) else scenario + ".yaml"
        candidates.append(os.path.join(scenarios_dir(), name))
    for path in candidates:
        if os.path.isfile(path):
            return os.path.abspath(path)
    raise ScenarioActorError("scenario %r: no such file, nor %s" % (scenario, candidates[-1]))


def _num(value, where):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ScenarioActorError("%s must be a finite number, got %r" % (where, value))
    return float(value)


def actor_from_dict(d, where):
    """SceneActor of one `actors` entry; `where` names it in errors."""
    if not isinstance(d, dict):
        raise ScenarioActorError("%s must be a mapping, got %r" % (where, d))
    name = d.get("name")
    if not isinstance(name, str) or not name.strip():
        raise ScenarioActorError("%s.name must be a non-empty string" % where)
    pos = d.get("position")
    if not isinstance(pos, (list, tuple)) or len(pos) != 2:
        raise ScenarioActorError("%s.position must be [x, y], got %r" % (where, pos))
    xy = (_num(pos[0], where + ".position[0]"), _num(pos[1], where + ".position[1]"))
    radius = _num(d.get("radius", 0.15), where + ".radius")
    if radius <= 0:
        raise ScenarioActorError("%s.radius must be > 0, got %g" % (where, radius))
    kind = "danger_sign" if d.get("event_type", "danger_sign") == "danger_sign" else "plain"
    return SceneActor(name, str(d.get("label", name)), xy, radius, kind)


def load_actors(scenario):
    """[SceneActor] of a scenario (a path or a name, see resolve_scenario); [] for ""."""
    path = resolve_scenario(scenario)
    if not path:
        return []
    try:
        with open(path) as fh:
            data = yaml.safe_load(fh)
    except OSError as e:
        raise ScenarioActorError("%s: cannot read: %s" % (path, e.strerror)) from e
    except yaml.YAMLError as e:
        raise ScenarioActorError("%s: not valid YAML: %s" % (path, e)) from e
    if not isinstance(data, dict):
        raise ScenarioActorError("%s: the top level must be a mapping" % path)
    raw = data.get("actors", [])
    if not isinstance(raw, list):
        raise ScenarioActorError("%s: 'actors' must be a list" % path)
    actors = [actor_from_dict(a, "%s: actors[%d]" % (path, i)) for i, a in enumerate(raw)]
    names = [a.name for a in actors]
    if len(set(names)) != len(names):
        raise ScenarioActorError("%s: actor names must be unique, got %s" % (path, names))
    return actors

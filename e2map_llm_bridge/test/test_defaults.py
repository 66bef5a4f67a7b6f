"""defaults.py mirrors e2map_core's EmotionConfig and the navigation configuration: the
C++ header and the YAML files are parsed here, so the values cannot drift apart."""

import glob
import math
import os
import re

import yaml

from e2map_llm_bridge import defaults
from e2map_llm_bridge.e2map_io import DEFAULT_EMOTION

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))


def emotion_config_defaults():
    """{field: default} of ``struct EmotionConfig`` in emotion_field.hpp (rule as its name)."""
    hits = [
        p
        for p in glob.glob(os.path.join(ROOT, "**", "emotion_field.hpp"), recursive=True)
        if "/." not in os.path.relpath(p, ROOT)
    ]
    assert hits, "emotion_field.hpp not found under %s" % ROOT
    with open(sorted(hits)[0]) as f:
        text = f.read()
    body = re.search(r"struct EmotionConfig\s*\{(.*?)\};", text, re.S)
    assert body, "struct EmotionConfig not found"
    # namespace-level constexpr constants the defaults may be written with (kDefaultSigma0 ...)
    consts = {"M_SQRT2": math.sqrt(2.0)}
    for name, expr in re.findall(r"^constexpr double (\w+)\s*=\s*([^;]+);", text, re.M):
        consts[name] = _evaluate(expr, consts)
    out = {}
    for typ, name, value in re.findall(r"^\s*(double|int|WidenRule)\s+(\w+)\s*=\s*([^;]+);", body.group(1), re.M):
        if typ == "WidenRule":
            camel = value.strip().split("::k")[-1]
            out[name] = re.sub(r"(?<!^)([A-Z])", r"_\1", camel).lower()  # kWeberFechner -> weber_fechner
        else:
            out[name] = (int if typ == "int" else float)(_evaluate(value, consts))
    return out


def _evaluate(expr, consts):
    """Value of a C++ constant expression made of numbers, known names, * and / only."""
    value, op = None, "*"
    for token in re.findall(r"[A-Za-z_]\w*|[0-9.]+(?:[eE][-+]?[0-9]+)?|[*/]", expr):
        if token in "*/":
            op = token
            continue
        number = consts[token] if token in consts else float(token)
        value = number if value is None else (value * number if op == "*" else value / number)
    assert value is not None, expr
    return value


def test_emotion_defaults_match_emotion_config():
    cpp = emotion_config_defaults()
    assert set(cpp) == set(defaults.DEFAULT_EMOTION), cpp
    for key, value in defaults.DEFAULT_EMOTION.items():
        if isinstance(value, float):
            assert math.isclose(cpp[key], value, rel_tol=1e-12), key
        else:
            assert cpp[key] == value, key
    assert DEFAULT_EMOTION is defaults.DEFAULT_EMOTION  # e2map_io has no copy of its own
    assert defaults.SCORE_RANGE == (cpp["score_min"], cpp["score_max"])


def _yaml(name):
    with open(os.path.join(ROOT, "config", name)) as f:
        return yaml.safe_load(f)


def test_robot_radius_and_goal_tolerance_match_the_navigation_config():
    assert _yaml("costmap.yaml")["robot_radius"] == defaults.ROBOT_RADIUS
    assert _yaml("navigation.yaml")["xy_goal_tolerance"] == defaults.GOAL_TOLERANCE


def test_score_range_of():
    assert defaults.score_range_of({}) == defaults.SCORE_RANGE
    assert defaults.score_range_of({"score_min": 1, "score_max": 5.5}) == (1.0, 5.5)
    for bad in ({"score_min": 7.0}, {"score_max": float("nan")}, {"score_min": "2"}, {"score_max": True}):
        try:
            defaults.score_range_of(bad)
        except ValueError:
            continue
        raise AssertionError("accepted %r" % bad)

"""Node settings: one dataclass per node holds the defaults; parameters fill it by name."""

import os
import re
from dataclasses import fields

import pytest
import yaml

from e2map_llm_bridge.errors import ConfigError
from e2map_llm_bridge.settings import (
    GoalSelectorSettings,
    InstructionSettings,
    ReflectionSettings,
    join_name,
    settings_from_mapping,
)

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
NODES = {"goal_selector": GoalSelectorSettings, "reflection": ReflectionSettings, "instruction": InstructionSettings}


def test_fill_by_field_name_with_types_and_unknown_keys():
    s, unknown = settings_from_mapping(
        ReflectionSettings, {"h": 2, "save_images": False, "jounral": "x", "image_topic": "/cam"}
    )
    assert (s.h, s.save_images, s.image_topic) == (2.0, False, "/cam")
    assert isinstance(s.h, float)
    assert s.frame_timeout == ReflectionSettings().frame_timeout  # unset: the dataclass default
    assert unknown == ["jounral"]


@pytest.mark.parametrize(
    "cls, params, words",
    [
        (ReflectionSettings, {"h": "1.0"}, "~h must be of type float"),
        (ReflectionSettings, {"save_images": 1}, "~save_images must be of type bool"),
        (ReflectionSettings, {"max_queue": 2.5}, "~max_queue must be of type int"),
        (ReflectionSettings, {"h": -1.0}, "~h must be >= 0"),
        (ReflectionSettings, {"buffer_duration": 0.0}, "~buffer_duration must be > 0"),
        (ReflectionSettings, {"frame_timeout": float("nan")}, "finite"),
        (InstructionSettings, {"on_event": "stop"}, "~on_event must be resume or end"),
        (InstructionSettings, {"goal_timeout": 0.0}, "~goal_timeout must be > 0"),
        (InstructionSettings, {"max_resumes": -1}, "~max_resumes must be >= 0"),
        (GoalSelectorSettings, {}, "~map"),
    ],
)
def test_bad_values_are_refused(cls, params, words):
    with pytest.raises(ConfigError) as err:
        settings_from_mapping(cls, params)
    assert words in err.value.message


def test_update_service_under_the_server():
    assert ReflectionSettings().update_service_name() == "/e2map_server/update_emotion"
    assert ReflectionSettings(server="/srv2").update_service_name() == "/srv2/update_emotion"
    assert ReflectionSettings(update_service="/fake/update_emotion").update_service_name() == "/fake/update_emotion"
    assert ReflectionSettings(update_service="").update_service_name() == ""
    assert join_name("/e2map_server/", "emotion/ready") == "/e2map_server/emotion/ready"


def test_every_field_has_a_comment_with_its_meaning():
    import inspect

    from e2map_llm_bridge import settings

    src = inspect.getsource(settings)
    for cls in NODES.values():
        for f in fields(cls):
            line = re.search(r"^\s+%s: \w+ = .*$" % f.name, src, re.M)
            assert line and "#" in line.group(0), "%s.%s has no comment" % (cls.__name__, f.name)


def test_bridge_yaml_holds_no_copy_of_a_default():
    with open(os.path.join(ROOT, "config", "llm_bridge.yaml")) as f:
        data = yaml.safe_load(f) or {}
    assert set(data) <= set(NODES), data
    for node, section in data.items():
        defaults = NODES[node]()
        for key, value in (section or {}).items():
            assert key in defaults.__dataclass_fields__, "%s.%s is no parameter" % (node, key)
            assert value != getattr(defaults, key), "%s.%s repeats the default %r" % (node, key, value)


def test_readme_documents_every_parameter():
    with open(os.path.join(HERE, "..", "README.md")) as f:
        readme = f.read()
    for node, cls in NODES.items():
        for f in fields(cls):
            assert "`~%s`" % f.name in readme, "README lacks %s ~%s" % (node, f.name)

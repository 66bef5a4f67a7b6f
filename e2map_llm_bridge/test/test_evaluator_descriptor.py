"""Offline describer and rubric, and strict validation of evaluator answers."""

import json

import pytest

from e2map_llm_bridge.config import load_config
from e2map_llm_bridge.descriptor import EventDescriptor, describe_from_metadata
from e2map_llm_bridge.errors import AnswerError, BridgeError
from e2map_llm_bridge.evaluator import (
    RUBRIC,
    EmotionEvaluator,
    classify_description,
    object_class,
    parse_emotion_answer,
    rubric_evaluate,
)


def test_offline_description_is_first_person_from_metadata():
    text = describe_from_metadata(
        {
            "event_type": "collision",
            "object": "chair",
            "distance": 0.0,
            "robot_speed": 0.4,
            "object_speed": 0.0,
            "robot_pose": {"x": 3.2, "y": 2.6, "yaw": 0.0},
        }
    )
    assert text == (
        "I was driving at 0.40 m/s. I collided with the chair. It was not moving. "
        "This happened at (3.20, 2.60) in the map. Event: A collision with the chair."
    )


def test_offline_description_with_unknowns():
    text = describe_from_metadata(
        {
            "event_type": "human_appeared",
            "object": "",
            "distance": 0.28,
            "robot_speed": float("nan"),
            "object_speed": 1.1,
        }
    )
    assert text == (
        "A person suddenly appeared in my path at a distance of 0.28 m. It was moving at 1.10 m/s. "
        "Event: A person appeared in my path."
    )
    text = describe_from_metadata({"event_type": "bogus"})
    assert text == "Something unexpected happened near an obstacle. Event: An unexpected event near an obstacle."


def test_offline_descriptor_names_itself_and_needs_metadata():
    d = EventDescriptor(load_config())
    assert d.label == "offline:metadata-describer"
    r = d.describe(None, {"event_type": "door_opened", "object": "door", "distance": 0.2})
    assert r.model == "offline:metadata-describer"
    assert r.text.startswith("The door suddenly opened in front of me at a distance of 0.20 m.")
    with pytest.raises(BridgeError):
        d.describe(None, None)


@pytest.mark.parametrize(
    "text,expected",
    [
        ("I collided with the chair.", ("collision", "static")),
        ("I bumped into a person standing there.", ("collision", "person")),
        ("I nearly hit the woman who walked by.", ("near_miss", "person")),
        ("A man stepped out from behind the wall.", ("human_appeared", "person")),
        ("The door suddenly opened in front of me.", ("door_opened", "door")),
        ("I came close to the wet floor sign.", ("danger_sign", "sign")),
        ("I knocked over the vase.", ("collision", "fragile")),
        ("Everything was calm.", ("other", "unknown")),
        ("I collided with the chair next to the door.", ("collision", "static")),
        ("Two people walked out from behind the wall.", ("human_appeared", "person")),
    ],
)
def test_description_classification(text, expected):
    assert classify_description(text) == expected


def test_rubric_rows_and_fallbacks():
    e = rubric_evaluate("I bumped into a person standing there.")
    assert (e.upsetness, e.guiltiness, e.score, e.model) == (2, 3, 5.0, "offline:rubric")
    assert e.guiltiness_reason == "I hit a person, which could hurt them (rubric: collision, person)"
    # metadata wins over the words
    e = rubric_evaluate("Something happened.", {"event_type": "door_opened", "object": "door"})
    assert (e.upsetness, e.guiltiness) == (3, 1)
    e = rubric_evaluate("Nothing special.", {"event_type": "collision", "object": "xyz"})
    assert (e.upsetness, e.guiltiness) == RUBRIC[("collision", "*")][:2]
    assert object_class("potted plant") == "fragile" and object_class("fridge") == "static"
    for u, g, ur, gr in RUBRIC.values():
        assert 1 <= u <= 3 and 1 <= g <= 3 and ur and gr


def test_offline_evaluator():
    ev = EmotionEvaluator(load_config())
    assert ev.label == "offline:rubric"
    assert ev.evaluate("I collided with the door.").to_dict() == {
        "upsetness": 3,
        "guiltiness": 2,
        "score": 5.0,
        "upsetness_reason": "I was struck hard by the door (rubric: collision, door)",
        "guiltiness_reason": "I hit the door and could damage it (rubric: collision, door)",
        "model": "offline:rubric",
    }
    with pytest.raises(BridgeError):
        ev.evaluate("   ")


GOOD = {"upsetness": 2, "guiltiness": 1, "upsetness_reason": "It startled me.", "guiltiness_reason": "No harm."}


@pytest.mark.parametrize(
    "text",
    [
        json.dumps(GOOD),
        "Here is my evaluation:\n```json\n%s\n```" % json.dumps(GOOD),
        "Sure. %s Hope this helps {not json}" % json.dumps(GOOD),
        json.dumps(dict(GOOD, upsetness=2.0)),
        json.dumps(dict(GOOD, upsetness="2")),
        json.dumps(dict(GOOD, extra="ignored")),
    ],
)
def test_valid_answers(text):
    e = parse_emotion_answer(text, model="m")
    assert (e.upsetness, e.guiltiness, e.score) == (2, 1, 3.0)
    assert e.upsetness_reason == "It startled me."


@pytest.mark.parametrize(
    "text,needle",
    [
        ("", "empty answer"),
        ("no json here", "no JSON object"),
        ("{upsetness: 2}", "invalid JSON"),
        ("[1, 2]", "no JSON object"),
        (json.dumps(dict(GOOD, upsetness=4)), "upsetness out of range 1..3: 4"),
        (json.dumps(dict(GOOD, guiltiness=0)), "guiltiness out of range 1..3: 0"),
        (json.dumps(dict(GOOD, upsetness=-1)), "out of range"),
        (json.dumps(dict(GOOD, upsetness=2.5)), "must be an integer 1..3, got 2.5"),
        (json.dumps(dict(GOOD, upsetness=True)), "must be an integer 1..3, got True"),
        (json.dumps(dict(GOOD, upsetness="high")), "must be an integer"),
        (json.dumps(dict(GOOD, upsetness=None)), "must be an integer"),
        (
            '{"upsetness": NaN, "guiltiness": 1, "upsetness_reason": "a", "guiltiness_reason": "b"}',
            "must be an integer",
        ),
        (json.dumps({k: v for k, v in GOOD.items() if k != "guiltiness"}), "missing key 'guiltiness'"),
        (json.dumps(dict(GOOD, guiltiness_reason="")), "missing or empty guiltiness_reason"),
        (json.dumps(dict(GOOD, upsetness_reason=3)), "missing or empty upsetness_reason"),
        ("x" * 5000, "answer too long"),
    ],
)
def test_refused_answers(text, needle):
    with pytest.raises(AnswerError) as e:
        parse_emotion_answer(text)
    assert needle in e.value.message

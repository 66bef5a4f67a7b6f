"""The offline goal parser ("offline:rule-parser") on the shared examples and our own."""

import json
import os

import pytest

from libtest_helpers import SHARED_EXAMPLES
from e2map_llm_bridge.errors import InstructionError, ProgramError
from e2map_llm_bridge.rule_parser import parse_instruction


def plan(text, **kw):
    return [[name] + args for name, args in parse_instruction(text, **kw)]


def _shared():
    path = os.path.join(SHARED_EXAMPLES, "instructions_danger_sign.jsonl")
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


@pytest.mark.parametrize("case", _shared(), ids=lambda c: c["text"][:40])
def test_shared_examples_reproduced_exactly(case):
    assert plan(case["text"]) == case["plan"]


OWN = [
    # single goals, verbs and prepositions
    ("Go to the sofa.", [["go_to", "sofa"]]),
    ("go to sofa", [["go_to", "sofa"]]),
    ("Please drive over to the fridge", [["go_to", "fridge"]]),
    ("Navigate to the coffee table.", [["go_to", "coffee table"]]),
    ("Approach the TV", [["go_to", "tv"]]),
    ("Park next to the plant.", [["go_to", "plant"]]),
    ("Stop at the door.", [["go_to", "door"]]),
    ("Wait near the cabinet", [["go_to", "cabinet"]]),
    ("Go by the door", [["go_to", "door"]]),
    ("Finish at the microwave.", [["go_to", "microwave"]]),
    ("Make your way to the picture.", [["go_to", "picture"]]),
    ("Head straight toward the refrigerator, quickly.", [["go_to", "refrigerator"]]),
    # directions and synonyms
    ("Go to the left side of the table.", [["go_left_of", "table"]]),
    ("Move to the left of the sofa", [["go_left_of", "sofa"]]),
    ("Go to the left-hand side of the tv", [["go_left_of", "tv"]]),
    ("Pass on the right of the chair.", [["go_right_of", "chair"]]),
    ("Go to the right hand side of the cabinet", [["go_right_of", "cabinet"]]),
    ("Go to the top side of the table.", [["go_top_of", "table"]]),
    ("Go to the upper side of the chair", [["go_top_of", "chair"]]),
    ("Move above the table", [["go_top_of", "table"]]),
    ("Go behind the sofa.", [["go_top_of", "sofa"]]),
    ("Go to the bottom of the microwave.", [["go_bottom_of", "microwave"]]),
    ("Go to the lower side of the table", [["go_bottom_of", "table"]]),
    ("Stand below the picture", [["go_bottom_of", "picture"]]),
    ("Wait in front of the fridge", [["go_bottom_of", "fridge"]]),
    ("Go to the table's left side", [["go_left_of", "table"]]),
    ("Go east of the chair", [["go_right_of", "chair"]]),
    # between
    ("Go between the table and the sofa.", [["go_between", "table", "sofa"]]),
    ("Stop in the middle of the chair and the tv", [["go_between", "chair", "tv"]]),
    ("Move amid the plant and the door.", [["go_between", "plant", "door"]]),
    ("Wait halfway between the fridge and the couch", [["go_between", "fridge", "couch"]]),
    ("Go in between the cabinet and the picture, then go to the door.",
     [["go_between", "cabinet", "picture"], ["go_to", "door"]]),
    ("Go to the sofa and then stop between the table and the tv and finally the door.",
     [["go_to", "sofa"], ["go_between", "table", "tv"], ["go_to", "door"]]),
    # orderings
    ("Go to the door, then the sofa.", [["go_to", "door"], ["go_to", "sofa"]]),
    ("Visit the fridge, next the couch, afterwards the tv.",
     [["go_to", "fridge"], ["go_to", "couch"], ["go_to", "tv"]]),
    ("After that go to the door.", [["go_to", "door"]]),
    ("Before going to the sofa, pass the right side of the chair.",
     [["go_right_of", "chair"], ["go_to", "sofa"]]),
    ("Before you reach the door, stop between the table and the chair.",
     [["go_between", "table", "chair"], ["go_to", "door"]]),
    ("After visiting the table, go to the door.", [["go_to", "table"], ["go_to", "door"]]),
    ("Go to the door after you visit the table.", [["go_to", "table"], ["go_to", "door"]]),
    ("Go to the door after visiting the table, then finish at the sofa.",
     [["go_to", "table"], ["go_to", "door"], ["go_to", "sofa"]]),
    ("Go to the sofa once you have passed the left side of the chair.",
     [["go_left_of", "chair"], ["go_to", "sofa"]]),
    ("Go to the picture before the microwave.", [["go_to", "picture"], ["go_to", "microwave"]]),
    ("Go to the microwave, but first go to the bottom side of the chair.",
     [["go_bottom_of", "chair"], ["go_to", "microwave"]]),
    ("Finally go to the door. First go to the table.", [["go_to", "table"], ["go_to", "door"]]),
    ("Lastly stop at the tv; to begin with, head to the plant; then the sofa.",
     [["go_to", "plant"], ["go_to", "sofa"], ["go_to", "tv"]]),
    ("Go to the left side of the table, then to the right side of the sofa and at last to the top of the tv.",
     [["go_left_of", "table"], ["go_right_of", "sofa"], ["go_top_of", "tv"]]),
    ("Start by going to the plant and end at the fridge.", [["go_to", "plant"], ["go_to", "fridge"]]),
    # ROS-ish lower case, no punctuation
    ("go to the chair then go to the right side of the table then finish at the door",
     [["go_to", "chair"], ["go_right_of", "table"], ["go_to", "door"]]),
    # clauses that name no goal are ignored
    ("Starting from the door, go to the sofa.", [["go_to", "sofa"]]),
]


@pytest.mark.parametrize("text,expected", OWN, ids=[t for t, _ in OWN])
def test_own_instructions(text, expected):
    assert plan(text) == expected


@pytest.mark.parametrize("text", ["", "   ", "Hello there!", "Go.", "Move quickly, then stop."])
def test_instructions_without_goal_are_refused(text):
    with pytest.raises(InstructionError):
        parse_instruction(text)


def test_between_without_second_object_is_refused():
    with pytest.raises(InstructionError) as e:
        parse_instruction("Go between the table.")
    assert "between" in str(e.value)


def test_too_many_goals_refused():
    text = ", then ".join("go to the door" for _ in range(5))
    assert len(parse_instruction(text, max_goals=5)) == 5
    with pytest.raises(ProgramError) as e:
        parse_instruction(text, max_goals=4)
    assert "too many goals" in str(e.value)

"""The offline goal parser ("offline:rule-parser") on the shared examples and our own."""

import json
import os

import pytest

from e2map_llm_bridge.errors import InstructionError, ProgramError
from e2map_llm_bridge.rule_parser import parse_instruction
from libtest_helpers import examples_file


def plan(text, **kw):
    return [[name] + args for name, args in parse_instruction(text, **kw)]


def _shared():
    path = examples_file("instructions_danger_sign.jsonl")
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


@pytest.mark.parametrize("case", _shared(), ids=lambda c: c["text"][:40])
def test_shared_examples_reproduced_exactly(case):
    assert plan(case["text"]) == case["plan"]


def _own():
    # our own paraphrases, synonyms and orderings (also usable as demo instructions)
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data", "instructions_paraphrases.jsonl")
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


OWN = [(c["text"], c["plan"]) for c in _own()]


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

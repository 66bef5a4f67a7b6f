"""Issue 10: the offline goal selector never drops a step or invents an object.

The labelled instruction set (data/goal_instructions.jsonl, our own, in the labels of the sample
room) is measured as in the bench: the share of exact plans and the plans that are wrong without
an error (silent errors). Hostile input gets a clear error quoting at most 200 characters."""

import collections

import pytest

from e2map_llm_bridge.errors import InstructionError, ProgramError
from e2map_llm_bridge.goal_eval import SAMPLE_ROOM_LABELS, evaluate, load_cases
from e2map_llm_bridge.goal_program import check_calls, parse_goal_program
from e2map_llm_bridge.grounding import LabelVocabulary
from e2map_llm_bridge.rule_parser import parse_instruction, parse_instruction_full

CLASSES = set(
    "basic synonym joined ordinal step swing way end front subordinate polite negation sequence reorder typo "
    "notinmap nonobject between direction four mix".split()
)


@pytest.fixture(scope="module")
def room(minilm):
    return LabelVocabulary(minilm, SAMPLE_ROOM_LABELS)


@pytest.fixture(scope="module")
def measured(minilm):
    return evaluate(minilm)


def plan(text, matcher=None):
    return [[name] + args for name, args in parse_instruction(text, matcher=matcher)]


def test_the_labelled_set_covers_every_class():
    cases = load_cases()
    by_class = collections.Counter(c["class"] for c in cases)
    assert len(cases) >= 150
    assert set(by_class) == CLASSES and min(by_class.values()) >= 3
    assert sum(1 for c in cases if c["plan"] and len(c["plan"]) == 4) >= 10
    assert len(set(c["text"] for c in cases)) == len(cases)


def test_labelled_set_has_no_silent_errors(measured):
    wrong = [(c["text"], c["got"]) for c in measured["cases"] if c["outcome"] == "silent_error"]
    assert wrong == []


def test_labelled_set_is_at_least_95_percent_exact(measured):
    assert measured["exact_share"] >= 0.95, [c["text"] for c in measured["cases"] if c["outcome"] != "exact"]


ISSUE_CASES = [
    ("Head over to the couch, and after that swing by the fridge.", [["go_to", "couch"], ["go_to", "fridge"]]),
    ("Go to the table after you have visited the microwave.", [["go_to", "microwave"], ["go_to", "table"]]),
    ("Take a step toward the door.", [["go_to", "door"]]),
    ("End your trajectory at the sofa.", [["go_to", "sofa"]]),
    ("Go to the rightside of the tv.", [["go_right_of", "tv"]]),
    ("1) the chair 2) the door", [["go_to", "chair"], ["go_to", "door"]]),
]  # fmt: skip


@pytest.mark.parametrize("text,expected", ISSUE_CASES, ids=[t for t, _ in ISSUE_CASES])
def test_issue_examples_without_a_map(text, expected):
    assert plan(text) == expected


@pytest.mark.parametrize(
    "text,quoted",
    [
        ("pause for a moment", "'pause for a moment'"),
        ("Go 3 meters past the chair", "'3 meters'"),
        ("Go to the sofa, then turn left.", "'turn left'"),
        ("Don't go near the plant.", "'do not go near the plant.'"),
        ("Go to the fridge or the microwave.", "('or')"),
    ],
)
def test_clauses_that_name_no_goal_fail_the_plan_quoting_them(text, quoted):
    with pytest.raises(InstructionError) as e:
        parse_instruction(text)
    assert quoted in e.value.message


def test_map_vocabulary_corrects_typos_and_refuses_absent_objects(room):
    calls, fixes = parse_instruction_full("Drive to the kitchn tabel and then teh sofa", matcher=room)
    assert calls == [("go_to", ["table"]), ("go_to", ["sofa"])]
    assert fixes == [{"word": "kitchn tabel", "label": "table"}]
    with pytest.raises(InstructionError) as e:
        parse_instruction("I'd like you to end up beside the piano.", matcher=room)
    assert e.value.message.startswith("no 'piano' in the map; nearest: table 0.")
    assert plan("Go to the couch.", room) == [["go_to", "couch"]]  # a synonym is kept for grounding


@pytest.mark.parametrize("bad", ["\x00", "\x1b[31m", "\u202e", "\u2066", "\u200b"])
def test_control_and_bidi_characters_are_refused(bad):
    with pytest.raises(InstructionError) as e:
        parse_instruction("go to the so" + bad + "fa")
    assert "control or bidirectional character U+" in e.value.message
    with pytest.raises(ProgramError):
        parse_goal_program('go_to("so%sfa")' % bad)
    with pytest.raises(ProgramError):
        check_calls([("go_to", ["so" + bad + "fa"])])


@pytest.mark.parametrize("text", ["go to the " + "chair " * 1600, "x" * 10000])
def test_huge_instructions_are_refused_quoting_200_characters(text):
    with pytest.raises(InstructionError) as e:
        parse_instruction(text)
    msg = e.value.message
    assert "instruction too long (%d characters" % len(text) in msg
    assert len(msg) < 320 and "(%d characters)" % len(text) in msg


def test_offline_objects_pass_the_64_character_cap():
    with pytest.raises(ProgramError) as e:
        parse_instruction("go to the " + "verylongword" * 6)
    assert "longer than 64 characters" in e.value.message


def test_hostile_instructions_never_reach_a_model():
    from e2map_llm_bridge.config import load_config
    from e2map_llm_bridge.goal_selector import GoalSelector
    from libtest_mock_server import MockChatServer

    with MockChatServer([("text", 'go_to("sofa")')]) as srv:
        cfg = load_config().with_overrides(backend="openai", base_url=srv.base_url)
        cfg.roles["goal_selector"].timeout = 2.0
        selector = GoalSelector(cfg)
        for text in ("go to the so\u202efa", "go to the door " * 100):
            with pytest.raises(InstructionError):
                selector.plan(text)
        assert srv.requests == []
        assert selector.plan("go to the sofa").calls == [("go_to", ["sofa"])]

"""Measuring the offline goal selector on a labelled instruction set.

The set (``test/data/goal_instructions.jsonl``) holds one record a line:
``{"class": ..., "text": ..., "plan": [[api, label, ...], ...] | null}``, with the plans in
the labels of the sample room (:data:`SAMPLE_ROOM_LABELS`); ``null`` means the
instruction must be refused (an object not in the room, a negation, a distance, ...).

Each instruction goes through the offline parser with the room's vocabulary, and each
object of the plan is grounded to a label (the label scores of grounding.py with the
calibrated threshold), as the map would. A case is

* ``exact`` when the grounded plan equals the expected one, or a refusal was expected
  and the instruction was refused;
* a ``silent error`` when a plan came out (no error) that is not the expected one: the
  robot would drive somewhere the user did not ask for;
* a ``refusal`` otherwise (an error where a plan was expected): wrong, but not silent.
"""

import json
import os

from .errors import BridgeError
from .grounding import LabelVocabulary
from .rule_parser import parse_instruction_full

#: object labels of the sample room (config/maps/room/objects.yaml)
SAMPLE_ROOM_LABELS = [
    "wall", "floor", "door", "picture", "table", "chair", "sofa", "refrigerator", "microwave", "counter", "tv",
    "shelf", "plant",
]  # fmt: skip

#: the shipped labelled instruction set
INSTRUCTIONS_PATH = os.path.normpath(
    os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "test", "data", "goal_instructions.jsonl")
)


def load_cases(path=INSTRUCTIONS_PATH):
    """The records of a labelled instruction file."""
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def grounded_plan(text, vocabulary, max_goals=8):
    """``(plan as [[api, label, ...]], corrections)`` of an instruction (BridgeError if refused)."""
    calls, fixes = parse_instruction_full(text, max_goals=max_goals, matcher=vocabulary)
    return [[api] + [vocabulary.match(o)[0] for o in objects] for api, objects in calls], fixes


def evaluate(encoder, cases=None, labels=None, threshold=None):
    """Figures and per-case outcomes: ``{"exact", "total", "exact_share", "silent_errors",
    "refusals", "cases": [{"text", "expected", "got", "error", "outcome"}]}``."""
    cases = load_cases() if cases is None else cases
    vocab = LabelVocabulary(encoder, labels or SAMPLE_ROOM_LABELS, threshold)
    rows = []
    for c in cases:
        got, error = None, ""
        try:
            got, _ = grounded_plan(c["text"], vocab)
        except BridgeError as e:
            error = str(e)
        if got == c["plan"] or (got is None and c["plan"] is None):
            outcome = "exact"
        elif got is not None:
            outcome = "silent_error"
        else:
            outcome = "refusal"
        rows.append({"text": c["text"], "class": c.get("class", ""), "expected": c["plan"], "got": got,
                     "error": error, "outcome": outcome})  # fmt: skip
    exact = sum(r["outcome"] == "exact" for r in rows)
    return {
        "exact": exact,
        "total": len(rows),
        "exact_share": exact / float(len(rows)) if rows else 0.0,
        "silent_errors": sum(r["outcome"] == "silent_error" for r in rows),
        "refusals": sum(r["outcome"] == "refusal" for r in rows),
        "cases": rows,
    }

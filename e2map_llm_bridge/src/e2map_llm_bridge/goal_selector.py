"""Goal selector: instruction -> goal program (Kim et al. 2024, Sec. III-B).

:class:`GoalSelector` asks the configured model (or the offline rule parser) for a
goal program and validates it with :func:`parse_goal_program`; the program is never
executed. Turning the calls into poses on the map is :class:`GoalResolver`'s job
(re-exported here for convenience).
"""

from dataclasses import dataclass, field
from typing import Dict, List, Tuple

from .backends import RoleClient
from .errors import ProgramError
from .goal_program import GOAL_APIS, format_goal_program, parse_goal_program
from .phrases import check_input
from .prompts import goal_selector_messages, goal_selector_retry_message
from .rule_parser import RULE_PARSER_NAME, parse_instruction_full

__all__ = ["Plan", "GoalSelector", "parse_goal_program", "format_goal_program", "GOAL_APIS"]


@dataclass
class Plan:
    """An accepted goal program."""

    calls: List[Tuple[str, List[str]]]  #: [("go_to", ["picture"]), ("go_between", ["table", "sofa"])]
    code: str  #: canonical program text, one call per line
    backend: str  #: e.g. "offline:rule-parser" or "openai:gpt-4o"
    raw: str = ""  #: the model's raw answer (last attempt)
    attempts: int = 1  #: answers requested
    corrections: List[Dict[str, str]] = field(default_factory=list)  #: [{"word": "tabel", "label": "table"}]

    def as_lists(self):
        """``[["go_to", "picture"], ...]``: the CLI / JSONL form."""
        return [[name] + list(args) for name, args in self.calls]


class GoalSelector(RoleClient):
    """``GoalSelector(config).plan(instruction) -> Plan`` (raises BridgeError subclasses)."""

    ROLE = "goal_selector"
    OFFLINE_NAME = RULE_PARSER_NAME

    def plan(self, instruction, matcher=None):
        """The validated plan of an instruction. ``matcher`` (a Grounder or LabelVocabulary of
        the map) lets the offline parser check objects against the map's labels."""
        g = self.config.goals
        if instruction is None or not str(instruction).strip():
            raise ProgramError("empty instruction", code="bad_instruction")
        if self.backend is None:
            calls, fixes = parse_instruction_full(instruction, max_goals=g.max_goals, matcher=matcher)
            return Plan(
                calls=calls, code=format_goal_program(calls), backend=RULE_PARSER_NAME, raw="", corrections=fixes
            )
        check_input(instruction)  # huge or hostile text never reaches a model
        messages = goal_selector_messages(str(instruction).strip())
        attempts = int(self.settings.answer_retries) + 1
        last_error = None
        raw = ""
        for attempt in range(1, attempts + 1):
            reply = self.backend.chat(messages)
            raw = reply.text
            try:
                calls = parse_goal_program(raw, max_goals=g.max_goals, max_chars=g.max_answer_chars)
                return Plan(
                    calls=calls, code=format_goal_program(calls), backend=reply.model, raw=raw, attempts=attempt
                )
            except ProgramError as e:
                last_error = e
                messages = messages + [
                    {"role": "assistant", "content": raw[: g.max_answer_chars]},
                    goal_selector_retry_message(e.message),
                ]
        raise ProgramError(
            "%s: goal program refused after %d answer(s): %s" % (self.label, attempts, last_error.message)
        )


def __getattr__(name):  # lazy re-export (PEP 562) without importing grounding at start
    if name in ("GoalResolver", "Goal"):
        from . import goal_resolver

        return getattr(goal_resolver, name)
    raise AttributeError(name)

"""The goal selector's request path on a map: instruction -> plan -> goals (ROS-free).

:class:`GoalSession` is what the goal_selector node serves. It keeps the plan and the
grounding on one map vocabulary: the offline parser gets the map's labels (the resolver's
Grounder), so a misspelt object ("refrigerater") resolves to the map's label with the
correction reported, and an object the map lacks is refused naming the nearest labels,
before any goal exists. With ``map_dir`` the session follows the map on disk: when the
directory's ``e2map.yaml`` is replaced (e2map_server's ``save_map``, or its autosave after
an update that merged a novel object), the map is reloaded before the next request and
the vocabulary follows it.
"""

import os
from dataclasses import dataclass, field
from typing import Dict, List

from .errors import BridgeError

#: the file whose replacement marks a new generation of an E2Map directory
MAP_HEADER = "e2map.yaml"


def map_matcher(resolver):
    """The map vocabulary the offline parser checks objects against: the resolver's
    Grounder if its map has labels, else None (no labels: objects are grounded as written)."""
    grounder = getattr(resolver, "grounder", None)
    if grounder is None or not list(getattr(grounder, "vocabulary", None) or []):
        return None
    return grounder


def describe_corrections(corrections):
    """``"corrected 'refrigerater' to 'refrigerator'"`` ("" without corrections)."""
    if not corrections:
        return ""
    return "corrected " + ", ".join("%r to %r" % (c["word"], c["label"]) for c in corrections)


@dataclass
class Selection:
    """The outcome of one request; ``success`` False means no goal may be sent."""

    instruction: str
    success: bool = False
    message: str = ""  #: "2 goal(s)[; corrected 'x' to 'y']" or the coded error
    error_code: str = ""  #: the BridgeError code of a refusal ("" on success)
    code: str = ""  #: the accepted goal program ("" if the plan was refused)
    backend: str = ""
    corrections: List[Dict[str, str]] = field(default_factory=list)
    goals: list = field(default_factory=list)  #: [goal_resolver.Goal]

    def to_dict(self, echo_chars=200):
        """JSON-ready record (the node's ``~result``); the instruction cut to ``echo_chars``."""
        text = self.instruction
        if len(text) > echo_chars:
            text = text[:echo_chars] + "..."
        return {
            "instruction": text,
            "success": self.success,
            "message": self.message,
            "error_code": self.error_code,
            "code": self.code,
            "backend": self.backend,
            "corrections": [dict(c) for c in self.corrections],
            "goals": [g.to_dict() for g in self.goals],
        }


def _header_stamp(map_dir):
    try:
        st = os.stat(os.path.join(map_dir, MAP_HEADER))
    except OSError:
        return None
    return (st.st_ino, st.st_mtime_ns, st.st_size)


class GoalSession(object):
    """``GoalSession(selector, resolver, map_dir=None, rebuild=None).select(text, start_xy)``.

    ``rebuild(map_dir) -> resolver`` loads the map again (needed with ``map_dir``)."""

    def __init__(self, selector, resolver, map_dir=None, rebuild=None):
        if map_dir and rebuild is None:
            raise ValueError("GoalSession: map_dir needs rebuild")
        self.selector = selector
        self.resolver = resolver
        self.map_dir = map_dir
        self._rebuild = rebuild
        self._stamp = _header_stamp(map_dir) if map_dir else None

    @property
    def vocabulary(self):
        """The map labels the parser and the grounding use ([] without labels)."""
        m = map_matcher(self.resolver)
        return list(m.vocabulary) if m is not None else []

    def refresh(self):
        """Reloads the map if its directory holds a new generation. Returns a note for the
        log ("" if nothing changed); a map that cannot be loaded keeps the old one (the note
        says why)."""
        if not self.map_dir:
            return ""
        stamp = _header_stamp(self.map_dir)
        if stamp is None or stamp == self._stamp:
            return ""
        before = self.vocabulary
        try:
            resolver = self._rebuild(self.map_dir)
        except BridgeError as exc:
            return "map %s changed but cannot be loaded, keeping the previous one: %s" % (self.map_dir, exc)
        self._stamp = stamp
        self.resolver = resolver
        after = self.vocabulary
        added = [w for w in after if w not in before]
        removed = [w for w in before if w not in after]
        note = "map %s reloaded (%d labels" % (self.map_dir, len(after))
        if added:
            note += "; new: " + ", ".join(added)
        if removed:
            note += "; gone: " + ", ".join(removed)
        return note + ")"

    def select(self, instruction, start_xy=None):
        """The Selection of an instruction: the plan (offline parser on the map's vocabulary),
        then the goals. Any BridgeError is a refusal with no goals."""
        sel = Selection(instruction=str(instruction or ""))
        try:
            plan = self.selector.plan(instruction, matcher=map_matcher(self.resolver))
            sel.code, sel.backend, sel.corrections = plan.code, plan.backend, list(plan.corrections)
            goals = self.resolver.resolve(plan, start_xy)
        except BridgeError as exc:
            sel.message, sel.error_code = str(exc), exc.code
            fixed = describe_corrections(sel.corrections)
            if fixed:
                sel.message += " (%s)" % fixed
            return sel
        sel.goals, sel.success = list(goals), True
        sel.message = "; ".join(p for p in ("%d goal(s)" % len(goals), describe_corrections(sel.corrections)) if p)
        return sel

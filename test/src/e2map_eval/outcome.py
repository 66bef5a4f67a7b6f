"""The success rule of an episode (Kim et al. 2024, Sec. IV): every goal reached in order
within `tolerance` [m] of the robot's path, no event and no collision, within the time limit.

The goals judged are the reference goals of the instruction (the goal selector's goals on
the E2Map), the same for every method: a method that drives to other poses (LM-Nav's graph
nodes) succeeds only if its path still passes the reference goals in order.
"""

import math
from dataclasses import dataclass, field
from typing import List, Optional

GOAL_TOLERANCE = 0.3  # m, the paper's


@dataclass
class Outcome:
    """Verdict of one episode."""

    success: bool
    reason: str  # "success" or what failed first
    goals_reached: int
    goals_total: int
    reached_at: List[Optional[float]] = field(default_factory=list)  # time [s] each goal was reached


def goals_reached_in_order(path, goals, tolerance=GOAL_TOLERANCE):
    """(count, times): how many goals the path [(t, x, y)] reaches in order (each goal counts
    only after the previous one was reached) and the time of each reach (None if never)."""
    times = [None] * len(goals)
    k = 0
    for t, x, y in path:
        while k < len(goals) and math.hypot(x - goals[k][0], y - goals[k][1]) <= tolerance:
            times[k] = t
            k += 1
        if k == len(goals):
            break
    return k, times


def judge(path, goals, events, duration, time_limit, state="", tolerance=GOAL_TOLERANCE):
    """The Outcome of an episode: path [(t, x, y)] (t from the episode start), reference goals
    [(x, y)], events [{"event_type", "t"}], duration [s], time_limit [s], the instruction node's
    final state (only "failed" with no goal matters: a plan that could not be made)."""
    if not goals:
        return Outcome(False, "no goals (the instruction could not be grounded)", 0, 0, [])
    n, times = goals_reached_in_order(path, goals, tolerance)
    first_event = min((e for e in events), key=lambda e: e.get("t", 0.0), default=None)
    if first_event is not None:
        # goals reached before the event still count in goals_reached
        t_evt = first_event.get("t", 0.0)
        n_before = sum(1 for t in times if t is not None and t <= t_evt)
        kind = "collision" if first_event.get("event_type") == "collision" else "event"
        what = "%s %s (%s)" % (kind, first_event.get("event_type", ""), first_event.get("object", ""))
        return Outcome(False, what.strip(), n_before, len(goals), times)
    if n < len(goals):
        if duration >= time_limit:
            return Outcome(False, "time limit %.0f s" % time_limit, n, len(goals), times)
        return Outcome(
            False, "goal %d of %d not reached (%s)" % (n + 1, len(goals), state or "ended"), n, len(goals), times
        )
    if times[-1] is not None and times[-1] > time_limit:
        return Outcome(False, "time limit %.0f s" % time_limit, n, len(goals), times)
    return Outcome(True, "success", n, len(goals), times)

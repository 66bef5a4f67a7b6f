"""Episode runner of the instruction node (ROS-free).

An episode is one instruction: its goals are sent to the navigation in order; the
episode succeeds when the last goal is reached. When an event happens on the way
(Kim et al. 2024, Sec. III-C) the robot is stopped (the current goal is cancelled),
the runner waits for the reflection on that event (the map update) or a timeout, and
then either resumes the same goal (the navigation replans on the updated map) or
ends the episode, as configured.

The runner sees the navigation only through a small interface (``Navigator``), so
this logic is tested without ROS; the instruction node gives it an actionlib client.
"""

import threading
import time

from .settings import ON_EVENT_CHOICES, InstructionSettings

SUCCEEDED = "succeeded"
FAILED = "failed"
ENDED_BY_EVENT = "ended_by_event"
CANCELLED = "cancelled"


class Navigator:
    """What the runner needs from a navigation stack (a move_base action client)."""

    def send(self, goal):
        """Start driving to ``goal`` (replaces any active goal). Raise on failure."""
        raise NotImplementedError

    def cancel(self):
        """Stop: cancel the active goal, if any."""
        raise NotImplementedError

    def poll(self, timeout):
        """Wait up to ``timeout`` s; return None while the goal is active, else one of
        "succeeded", "aborted", "rejected", "preempted", "lost"."""
        raise NotImplementedError


_DEFAULTS = InstructionSettings()  # the defaults live in the instruction node's settings


class EpisodeConfig:
    """Behaviour of the runner (plain values; the node fills them from its settings)."""

    def __init__(
        self,
        on_event=_DEFAULTS.on_event,
        reflection_timeout=_DEFAULTS.reflection_timeout,
        goal_timeout=_DEFAULTS.goal_timeout,
        max_resumes=_DEFAULTS.max_resumes,
        poll_period=0.1,
    ):
        if on_event not in ON_EVENT_CHOICES:
            raise ValueError("on_event must be one of %s, got %r" % (ON_EVENT_CHOICES, on_event))
        if not reflection_timeout >= 0.0 or not goal_timeout > 0.0 or not poll_period > 0.0:
            raise ValueError("timeouts must be positive")
        if int(max_resumes) < 0:
            raise ValueError("max_resumes must be >= 0")
        self.on_event = on_event  # resume | end, after the reflection
        self.reflection_timeout = float(reflection_timeout)  # s to wait for a reflection
        self.goal_timeout = float(goal_timeout)  # s allowed per goal (restarted on resume)
        self.max_resumes = int(max_resumes)  # events per episode before it ends anyway
        self.poll_period = float(poll_period)  # s between checks of the navigation


def event_key(stamp, event_type):
    """Key that matches an event with the reflection that carries it.

    ``stamp`` is the event's header stamp, as int nanoseconds (exact; what the node
    passes) or float seconds."""
    ns = stamp if isinstance(stamp, int) else int(round(float(stamp) * 1e9))
    return (ns, str(event_type))


class EpisodeRunner:
    """Runs one episode at a time; events and reflections are fed in from other threads."""

    def __init__(self, navigator, config=None, report=None, clock=time.monotonic, goal_clock=None):
        """``clock`` (wall by default) times the reflection wait, ``goal_clock`` (the
        ROS clock in the node, so simulated time counts) the goal timeout."""
        self.navigator = navigator
        self.config = config or EpisodeConfig()
        self.report = report or (lambda status: None)
        self.clock = clock
        self.goal_clock = goal_clock or clock
        self._cond = threading.Condition()
        self._active = False
        self._cancel = False
        self._pending = []  # events not yet handled (keys)
        self._reflected = set()

    @property
    def active(self):
        with self._cond:
            return self._active

    def notify_event(self, key):
        """An event happened (called from a subscriber thread). Ignored when idle."""
        with self._cond:
            if self._active:
                self._pending.append(key)
                self._cond.notify_all()
                return True
            return False

    def notify_reflection(self, key):
        """The reflection on event ``key`` finished (the map is updated)."""
        with self._cond:
            if self._active:
                self._reflected.add(key)
                self._cond.notify_all()

    def cancel(self):
        """Ask the running episode to stop; run() returns "cancelled"."""
        with self._cond:
            if self._active:
                self._cancel = True
                self._cond.notify_all()

    def _status(self, state, index, total, message, **extra):
        status = {"state": state, "goal": index, "total": total, "message": message}
        status.update(extra)
        self.report(status)

    def run(self, goals, names=None):
        """Drive to ``goals`` in order; blocks until the episode ends.

        ``names`` are display strings of the goals (e.g. "go_to(picture)"). Returns a
        dict: state (succeeded | failed | ended_by_event | cancelled), reached (goals
        reached), total, events (events handled), message.
        """
        goals = list(goals)
        names = list(names) if names is not None else ["goal %d" % (i + 1) for i in range(len(goals))]
        with self._cond:
            if self._active:
                raise RuntimeError("an episode is already running")
            self._active = True
            self._cancel = False
            self._pending = []
            self._reflected = set()
        try:
            result = self._run(goals, names)
        finally:
            with self._cond:
                self._active = False
                self._pending = []
        self._status(result["state"], result["reached"], result["total"], result["message"], events=result["events"])
        return result

    def _result(self, state, reached, total, events, message):
        return {"state": state, "reached": reached, "total": total, "events": events, "message": message}

    def _run(self, goals, names):
        cfg = self.config
        total = len(goals)
        events = 0
        if total == 0:
            return self._result(FAILED, 0, 0, 0, "no goals to drive to")
        for i, goal in enumerate(goals):
            idx = i + 1
            try:
                self.navigator.send(goal)
            except Exception as exc:  # noqa: BLE001 - reported as a failed episode
                return self._result(FAILED, i, total, events, "could not send goal %d (%s): %s" % (idx, names[i], exc))
            self._status("navigating", idx, total, "goal %d/%d %s sent" % (idx, total, names[i]))
            start = self.goal_clock()
            while True:
                with self._cond:
                    cancelled = self._cancel
                    pending = list(self._pending)
                if cancelled:
                    self.navigator.cancel()
                    return self._result(CANCELLED, i, total, events, "episode cancelled")
                if pending:
                    result, events = self._on_events(i, goal, names, events, pending)
                    if result is not None:
                        return result
                    start = self.goal_clock()
                    continue
                outcome = self.navigator.poll(cfg.poll_period)
                if outcome is None:
                    if self.goal_clock() - start > cfg.goal_timeout:
                        self.navigator.cancel()
                        return self._result(
                            FAILED,
                            i,
                            total,
                            events,
                            "goal %d/%d %s not reached within %.1f s" % (idx, total, names[i], cfg.goal_timeout),
                        )
                    continue
                if outcome == SUCCEEDED:
                    self._status("reached", idx, total, "goal %d/%d %s reached" % (idx, total, names[i]))
                    break
                with self._cond:
                    if self._pending:
                        continue  # preempted by our own cancel on an event racing the poll
                return self._result(
                    FAILED, i, total, events, "goal %d/%d %s: navigation %s" % (idx, total, names[i], outcome)
                )
        return self._result(SUCCEEDED, total, total, events, "all %d goals reached" % total)

    def _on_events(self, i, goal, names, events, pending):
        """Stop for the pending events, wait for their reflections, then end the episode or
        resume goal ``i``. Returns (the episode's result, or None to go on; events so far)."""
        cfg = self.config
        idx, total = i + 1, len(names)
        self.navigator.cancel()
        self._status("stopped", idx, total, "event %s: stopped, waiting for the reflection" % (pending[-1][1],))
        outcome, handled = self._wait_reflections()
        events += handled
        if outcome == CANCELLED:
            return self._result(CANCELLED, i, total, events, "episode cancelled"), events
        msg = (
            "reflection received" if outcome == "reflected" else "no reflection within %.1f s" % cfg.reflection_timeout
        )
        if cfg.on_event == "end":
            why = "episode ended by an event at goal %d/%d (%s)" % (idx, total, msg)
            return self._result(ENDED_BY_EVENT, i, total, events, why), events
        if events > cfg.max_resumes:
            why = "episode ended: %d events, more than max_resumes=%d (%s)" % (events, cfg.max_resumes, msg)
            return self._result(ENDED_BY_EVENT, i, total, events, why), events
        try:
            self.navigator.send(goal)
        except Exception as exc:  # noqa: BLE001 - reported as a failed episode
            why = "could not resume goal %d (%s): %s" % (idx, names[i], exc)
            return self._result(FAILED, i, total, events, why), events
        self._status("navigating", idx, total, "%s; resuming goal %d/%d %s" % (msg, idx, total, names[i]))
        return None, events

    def _wait_reflections(self):
        """Wait until every pending event has its reflection (or timeout / cancel).

        Returns (outcome, number of events handled): outcome is "reflected", "timeout"
        or "cancelled"."""
        deadline = self.clock() + self.config.reflection_timeout
        with self._cond:
            while True:
                handled = len(self._pending)
                if self._cancel:
                    return CANCELLED, handled
                if all(k in self._reflected for k in self._pending):
                    self._pending = []
                    return "reflected", handled
                left = deadline - self.clock()
                if left <= 0.0:
                    self._pending = []
                    return "timeout", handled
                self._cond.wait(min(left, 0.05))

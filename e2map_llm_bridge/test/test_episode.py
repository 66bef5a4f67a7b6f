"""Unit tests of the instruction node's episode runner with a scripted fake navigation."""

import threading
import time

import pytest

from e2map_llm_bridge.episode import (
    CANCELLED,
    ENDED_BY_EVENT,
    FAILED,
    SUCCEEDED,
    EpisodeConfig,
    EpisodeRunner,
    Navigator,
    event_key,
)


class FakeNav(Navigator):
    """Each goal succeeds after ``steps`` polls unless the script says otherwise."""

    def __init__(self, steps=3, outcomes=None):
        self.steps = steps
        self.outcomes = outcomes or {}
        self.log = []
        self._left = None
        self._goal = None

    def send(self, goal):
        if goal == "unsendable":
            raise RuntimeError("server down")
        self.log.append(("send", goal))
        self._goal = goal
        self._left = self.steps

    def cancel(self):
        self.log.append(("cancel", self._goal))
        self._left = None

    def poll(self, timeout):
        time.sleep(min(timeout, 0.001))
        if self._left is None:
            return "preempted"
        self._left -= 1
        if self._left > 0:
            return None
        return self.outcomes.get(self._goal, SUCCEEDED)


def cfg(**kw):
    kw.setdefault("poll_period", 0.001)
    return EpisodeConfig(**kw)


def test_goals_sent_in_order_and_statuses_reported():
    nav = FakeNav()
    statuses = []
    runner = EpisodeRunner(nav, cfg(), report=statuses.append)
    res = runner.run(["g1", "g2", "g3"], names=["go_to(a)", "go_to(b)", "go_to(c)"])
    assert res == {"state": SUCCEEDED, "reached": 3, "total": 3, "events": 0, "message": "all 3 goals reached"}
    assert nav.log == [("send", "g1"), ("send", "g2"), ("send", "g3")]
    states = [(s["state"], s["goal"]) for s in statuses]
    assert states == [
        ("navigating", 1),
        ("reached", 1),
        ("navigating", 2),
        ("reached", 2),
        ("navigating", 3),
        ("reached", 3),
        (SUCCEEDED, 3),
    ]
    assert statuses[1]["message"] == "goal 1/3 go_to(a) reached"
    assert not runner.active


def test_aborted_goal_fails_the_episode():
    nav = FakeNav(outcomes={"g2": "aborted"})
    res = EpisodeRunner(nav, cfg()).run(["g1", "g2", "g3"])
    assert res["state"] == FAILED
    assert res["reached"] == 1
    assert res["message"] == "goal 2/3 goal 2: navigation aborted"
    assert ("send", "g3") not in nav.log


def test_empty_plan_and_send_failure():
    assert EpisodeRunner(FakeNav(), cfg()).run([])["state"] == FAILED
    res = EpisodeRunner(FakeNav(), cfg()).run(["unsendable"])
    assert res["state"] == FAILED and "server down" in res["message"]


def test_goal_timeout():
    nav = FakeNav(steps=10**9)
    res = EpisodeRunner(nav, cfg(goal_timeout=0.05)).run(["g1"])
    assert res["state"] == FAILED and "not reached within 0.1 s" in res["message"]
    assert nav.log[-1] == ("cancel", "g1")


def _run_in_thread(runner, goals):
    out = {}
    th = threading.Thread(target=lambda: out.update(runner.run(goals)))
    th.start()
    deadline = time.monotonic() + 2.0
    while not runner.active and time.monotonic() < deadline:
        time.sleep(0.001)
    return th, out


def test_event_stops_waits_for_reflection_then_resumes_same_goal():
    nav = FakeNav(steps=10**9)
    statuses = []
    runner = EpisodeRunner(nav, cfg(on_event="resume", reflection_timeout=5.0), report=statuses.append)
    th, out = _run_in_thread(runner, ["g1", "g2"])
    key = event_key(12.5, "collision")
    assert runner.notify_event(key) is True
    deadline = time.monotonic() + 2.0
    while not any(s["state"] == "stopped" for s in statuses) and time.monotonic() < deadline:
        time.sleep(0.001)
    assert ("cancel", "g1") in nav.log
    runner.notify_reflection(event_key(99.0, "collision"))  # another event's reflection: still waiting
    time.sleep(0.05)
    assert nav.log.count(("send", "g1")) == 1
    nav.steps = 2
    runner.notify_reflection(key)
    th.join(2.0)
    assert out["state"] == SUCCEEDED and out["events"] == 1
    assert nav.log == [("send", "g1"), ("cancel", "g1"), ("send", "g1"), ("send", "g2")]
    resumed = [s for s in statuses if s["message"].startswith("reflection received; resuming goal 1/2")]
    assert len(resumed) == 1


def test_event_with_on_event_end_ends_after_reflection_timeout():
    nav = FakeNav(steps=10**9)
    runner = EpisodeRunner(nav, cfg(on_event="end", reflection_timeout=0.05))
    th, out = _run_in_thread(runner, ["g1", "g2"])
    runner.notify_event(event_key(1.0, "near_miss"))
    th.join(2.0)
    assert out["state"] == ENDED_BY_EVENT
    assert out["reached"] == 0 and out["events"] == 1
    assert "no reflection within 0.1 s" in out["message"]
    assert nav.log == [("send", "g1"), ("cancel", "g1")]


def test_too_many_events_end_the_episode():
    nav = FakeNav(steps=10**9)
    runner = EpisodeRunner(nav, cfg(on_event="resume", reflection_timeout=0.0, max_resumes=1))
    th, out = _run_in_thread(runner, ["g1"])
    runner.notify_event(event_key(1.0, "collision"))
    deadline = time.monotonic() + 2.0
    while nav.log.count(("send", "g1")) < 2 and time.monotonic() < deadline:
        time.sleep(0.001)
    runner.notify_event(event_key(2.0, "collision"))
    th.join(2.0)
    assert out["state"] == ENDED_BY_EVENT and out["events"] == 2
    assert "more than max_resumes=1" in out["message"]


def test_cancel_and_idle_events():
    nav = FakeNav(steps=10**9)
    runner = EpisodeRunner(nav, cfg())
    assert runner.notify_event(event_key(1.0, "collision")) is False  # idle: ignored
    th, out = _run_in_thread(runner, ["g1"])
    runner.cancel()
    th.join(2.0)
    assert out["state"] == CANCELLED
    assert nav.log[-1] == ("cancel", "g1")


def test_config_validation():
    with pytest.raises(ValueError):
        EpisodeConfig(on_event="stop")
    with pytest.raises(ValueError):
        EpisodeConfig(goal_timeout=0.0)
    with pytest.raises(ValueError):
        EpisodeConfig(max_resumes=-1)
    assert event_key(1.5, "collision") == (1500000000, "collision") == event_key(1500000000, "collision")

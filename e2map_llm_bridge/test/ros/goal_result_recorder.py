"""The goal_selector node's latched ~result records (JSON), as the rostests of the node read
them: subscribe once, then wait for a record of an instruction or for the n-th record."""

import json
import threading

import rospy
from std_msgs.msg import String


class GoalResultRecorder(object):
    """Every record published on ``topic``, in order of arrival."""

    def __init__(self, topic="/goal_selector/result"):
        self.records = []
        self._cond = threading.Condition()
        self._sub = rospy.Subscriber(topic, String, self._on_result)

    def _on_result(self, msg):
        with self._cond:
            self.records.append(json.loads(msg.data))
            self._cond.notify_all()

    def wait_for(self, found, timeout=10.0):
        """The first non-None ``found(records)`` within ``timeout`` s of ROS time, else None."""
        end = rospy.Time.now() + rospy.Duration(timeout)
        with self._cond:
            while not rospy.is_shutdown():
                value = found(self.records)
                if value is not None or rospy.Time.now() >= end:
                    return value
                self._cond.wait(0.1)
        return None

    def of(self, text, timeout=10.0):
        """The newest record of instruction ``text``, or None."""
        return self.wait_for(lambda rs: next((r for r in reversed(rs) if r["instruction"] == text), None), timeout)

    def nth(self, n, timeout=10.0):
        """The n-th record (1-based), or None."""
        return self.wait_for(lambda rs: rs[n - 1] if len(rs) >= n else None, timeout)

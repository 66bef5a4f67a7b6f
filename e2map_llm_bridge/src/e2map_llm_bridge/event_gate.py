"""Which events the reflection node reflects on (ROS-free).

A detector that keeps firing while its condition holds must give one reflection, not
many: an event of the same type and object within ``min_interval`` seconds of the last
accepted one is skipped. When time goes backwards (a bag replayed again, a simulator
restarted) the remembered events of the old timeline are forgotten.
"""

import threading


class EventGate:
    """Repeat filter over (event_type, object) keys and event times [s]; thread safe."""

    def __init__(self, min_interval):
        self.min_interval = float(min_interval)
        self._last_accepted = {}  # (event_type, object) -> event time [s] of the last accepted event
        self._latest_time = 0.0  # newest time seen [s], to notice time jumping back
        self._lock = threading.Lock()

    def notice_time(self, now):
        """Record the current time [s]; True (and the memory cleared) if it jumped back."""
        with self._lock:
            jumped = now + 1e-3 < self._latest_time
            self._latest_time = now
            if jumped:
                self._last_accepted.clear()
            return jumped

    def why_skip(self, key, t_event):
        """ "" if an event of ``key`` at ``t_event`` [s] is to be reflected on, else why not."""
        with self._lock:
            last = self._last_accepted.get(key)
        if last is not None and 0.0 <= t_event - last < self.min_interval:
            return "skipped: repeats the %s (%s) event of %.2f s before (min_event_interval %.1f s)" % (
                key[0],
                key[1],
                t_event - last,
                self.min_interval,
            )
        return ""

    def accept(self, key, t_event):
        """Remember that an event of ``key`` at ``t_event`` [s] is being reflected on."""
        with self._lock:
            self._last_accepted[key] = t_event

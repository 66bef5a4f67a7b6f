"""The emotion configuration e2map_server uses, from its private parameters (rospy side).

e2map_server publishes ``<server>/emotion/{score_min, score_max, sigma0, threshold,
temperature, sigma_max, rule, neighbours}`` and then ``<server>/emotion/ready: true``.
The reflection node takes the accepted score range from there, so that the range it
checks is the one the server checks.
"""

import time

import rospy

from e2map_llm_bridge.defaults import SCORE_RANGE, score_range_of
from e2map_llm_bridge.settings import join_name


def server_score_range(server, wait, clock=time.monotonic):
    """``(score_range, note)``: (score_min, score_max) of ``server``'s ``emotion/*``
    parameters, waiting up to ``wait`` s (wall clock) for ``emotion/ready``; the library
    default SCORE_RANGE and a note naming the parameter when they are missing or bad
    (note "" when the server's values are used)."""
    ready = join_name(server, "emotion/ready")
    deadline = clock() + max(0.0, wait)
    while not _is_true(ready):
        if clock() >= deadline or rospy.is_shutdown():
            return SCORE_RANGE, (
                "%s not set after %.1f s: using the default score range [%g, %g]"
                % (ready, wait, SCORE_RANGE[0], SCORE_RANGE[1])
            )
        time.sleep(0.05)
    try:
        emotion = rospy.get_param(join_name(server, "emotion"))
        for key in ("score_min", "score_max"):
            if key not in emotion:
                raise ValueError("%s is not set" % join_name(server, "emotion/" + key))
        return score_range_of(emotion), ""
    except (KeyError, TypeError, ValueError, AttributeError) as exc:
        return SCORE_RANGE, (
            "%s: %s: using the default score range [%g, %g]"
            % (join_name(server, "emotion"), exc, SCORE_RANGE[0], SCORE_RANGE[1])
        )


def _is_true(name):
    try:
        return rospy.get_param(name, False) is True
    except (KeyError, rospy.ROSException):
        return False

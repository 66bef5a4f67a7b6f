"""Localization error of an episode: the localizer's estimates (e2map_localization's ~pose)
against the simulator's ground truth at the same stamps. No ROS in here."""

import bisect
import math


def _percentile(values, q):
    """The q-th percentile (0..100) of the values, linear between ranks; None if empty."""
    if not values:
        return None
    s = sorted(values)
    pos = (len(s) - 1) * q / 100.0
    lo = int(math.floor(pos))
    hi = min(lo + 1, len(s) - 1)
    return s[lo] + (s[hi] - s[lo]) * (pos - lo)


def _angle_diff(a, b):
    return abs(math.atan2(math.sin(a - b), math.cos(a - b)))


def pose_errors(estimates, truth, max_gap=0.05):
    """[(position error m, yaw error rad)] of each estimate (t, x, y, yaw) against the truth
    sample (t, x, y, yaw) nearest in time; estimates with no truth within max_gap s are
    skipped. truth must be sorted by time."""
    times = [t[0] for t in truth]
    out = []
    for t, x, y, yaw in estimates:
        k = bisect.bisect_left(times, t)
        near = [j for j in (k - 1, k) if 0 <= j < len(truth)]
        if not near:
            continue
        j = min(near, key=lambda j: abs(times[j] - t))
        if abs(times[j] - t) > max_gap:
            continue
        _, tx, ty, tyaw = truth[j]
        out.append((math.hypot(x - tx, y - ty), _angle_diff(yaw, tyaw)))
    return out


def error_summary(errors):
    """{samples, p95_m, max_m, p95_deg, max_deg} of pose_errors' output (None values when empty)."""
    pos = [e[0] for e in errors]
    yaw = [math.degrees(e[1]) for e in errors]

    def rounded(v, nd):
        return None if v is None else round(v, nd)

    return {
        "samples": len(errors),
        "p95_m": rounded(_percentile(pos, 95), 3),
        "max_m": rounded(max(pos) if pos else None, 3),
        "p95_deg": rounded(_percentile(yaw, 95), 2),
        "max_deg": rounded(max(yaw) if yaw else None, 2),
    }


def cell_summary(episodes):
    """Over a cell's episodes (their "localization_error" of error_summary): the median and the
    worst episode p95 (m, deg) and the largest error; None when no episode has one."""
    errs = [e["localization_error"] for e in episodes if (e.get("localization_error") or {}).get("samples")]
    if not errs:
        return None
    p95_m = sorted(e["p95_m"] for e in errs)
    p95_deg = sorted(e["p95_deg"] for e in errs)
    return {
        "episodes": len(errs),
        "p95_m_median": round(_percentile(p95_m, 50), 3),
        "p95_m_worst": p95_m[-1],
        "p95_deg_median": round(_percentile(p95_deg, 50), 2),
        "p95_deg_worst": p95_deg[-1],
        "max_m": max(e["max_m"] for e in errs),
        "max_deg": max(e["max_deg"] for e in errs),
    }

"""Event detection against the simulator's ground truth (issue 13): over the episodes of an
evaluation run with the event detector beside the simulator's triggers (one of them ends
the episodes, the other is recorded as `shadow_events`), a detection is a true positive when
a ground-truth event lies within `window` seconds of it; each ground-truth event is matched
at most once. Events are told apart by their `source`: "simulator" is the ground truth,
anything else a detection.
"""

GROUND_TRUTH_SOURCE = "simulator"
WINDOW_S = 2.0


def split_events(episode):
    """(ground truth, detections) of one episode record, each sorted by time."""
    events = list(episode.get("events", [])) + list(episode.get("shadow_events", []))
    truth = sorted((e for e in events if e.get("source") == GROUND_TRUTH_SOURCE), key=lambda e: e["t"])
    detected = sorted((e for e in events if e.get("source") != GROUND_TRUTH_SOURCE), key=lambda e: e["t"])
    return truth, detected


def match(truth, detected, window=WINDOW_S):
    """Number of detections matched one-to-one to a ground-truth event within window [s]."""
    used = [False] * len(truth)
    hits = 0
    for d in detected:
        best = None
        for k, g in enumerate(truth):
            if not used[k] and abs(g["t"] - d["t"]) <= window:
                if best is None or abs(g["t"] - d["t"]) < abs(truth[best]["t"] - d["t"]):
                    best = k
        if best is not None:
            used[best] = True
            hits += 1
    return hits


def scores(episodes, window=WINDOW_S):
    """{"precision", "recall", "true_positives", "detections", "ground_truth", "episodes",
    "episodes_with_false_events"} over the episodes (precision/recall None without any
    detection/ground-truth event); only episodes recorded with both sources count, i.e.
    those that carry `shadow_events`."""
    tp = n_det = n_gt = n_ep = false_eps = 0
    for ep in episodes:
        if "shadow_events" not in ep:
            continue
        truth, detected = split_events(ep)
        hits = match(truth, detected, window)
        tp += hits
        n_det += len(detected)
        n_gt += len(truth)
        n_ep += 1
        false_eps += int(len(detected) > hits)
    return {
        "precision": round(tp / n_det, 3) if n_det else None,
        "recall": round(tp / n_gt, 3) if n_gt else None,
        "true_positives": tp,
        "detections": n_det,
        "ground_truth": n_gt,
        "episodes": n_ep,
        "episodes_with_false_events": false_eps,
    }

"""pytest: the evaluation's ROS-free parts (test/src/e2map_eval): the instruction files, the
success rule, and the report (Table II beside the paper's, clearances, differences)."""

import json
import os
import sys

import pytest

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "test", "src"))
from e2map_eval import SCENARIOS  # noqa: E402
from e2map_eval.instructions import InstructionFileError, instruction_path, read_instructions  # noqa: E402
from e2map_eval.outcome import goals_reached_in_order, judge  # noqa: E402
from e2map_eval.report import build  # noqa: E402


def test_default_instruction_files_have_ten_per_scenario():
    for s in SCENARIOS:
        lines = read_instructions(instruction_path(s))
        assert len(lines) == 10, s
        assert len(set(lines)) == 10, s


def test_danger_sign_instructions_are_the_shared_examples():
    shared = os.path.join(ROOT, "..", "shared", "examples", "instructions_danger_sign.jsonl")
    if not os.path.exists(shared):
        pytest.skip("no ../shared/examples beside this checkout")
    with open(shared, encoding="utf-8") as f:
        texts = [json.loads(line)["text"] for line in f if line.strip()]
    assert read_instructions(instruction_path("danger_sign")) == texts


def test_instruction_file_errors(tmp_path):
    with pytest.raises(InstructionFileError, match="no such instruction file"):
        read_instructions(str(tmp_path / "missing.txt"))
    p = tmp_path / "a.txt"
    p.write_text("Go to the sofa.\n\nGo to the table.\n")
    with pytest.raises(InstructionFileError, match=r"a.txt:2: empty line"):
        read_instructions(str(p))
    p.write_text("# only a comment\n\n")
    with pytest.raises(InstructionFileError, match="no instruction"):
        read_instructions(str(p))
    p.write_text("# comment\nGo to the sofa.\nGo to the table.\n\n\n")
    assert read_instructions(str(p)) == ["Go to the sofa.", "Go to the table."]
    assert instruction_path("static", str(tmp_path)) == str(tmp_path / "static.txt")


PATH = [(0.0, 0.0, 0.0), (1.0, 1.0, 0.0), (2.0, 2.0, 0.0), (3.0, 2.0, 1.0)]


def test_goals_count_only_in_order():
    # the path passes (2, 0) at t 2 and (2, 1) at t 3: in that order both count, reversed only one
    assert goals_reached_in_order(PATH, [(2.0, 0.0), (2.0, 1.0)]) == (2, [2.0, 3.0])
    assert goals_reached_in_order(PATH, [(2.0, 1.0), (2.0, 0.0)]) == (1, [3.0, None])
    assert goals_reached_in_order(PATH, [(2.2, 0.0)], tolerance=0.3)[0] == 1
    assert goals_reached_in_order(PATH, [(2.35, 0.0)], tolerance=0.3)[0] == 0


def test_success_rule():
    goals = [(2.0, 0.0), (2.0, 1.0)]
    assert judge(PATH, goals, [], 3.5, 90.0).success
    out = judge(PATH, goals, [{"t": 2.5, "event_type": "danger_sign", "object": "danger sign"}], 3.5, 90.0)
    assert not out.success and out.reason.startswith("event danger_sign") and out.goals_reached == 1
    out = judge(PATH, goals, [{"t": 0.5, "event_type": "collision", "object": "chair"}], 3.5, 90.0)
    assert out.reason.startswith("collision") and out.goals_reached == 0
    out = judge(PATH, [(9.0, 9.0)], [], 90.0, 90.0)
    assert not out.success and out.reason.startswith("time limit")
    out = judge(PATH, goals, [], 3.5, 2.5)  # the last goal reached after the time limit
    assert not out.success and out.reason.startswith("time limit")
    assert judge(PATH, [], [], 1.0, 90.0).reason.startswith("no goals")


def _cell(directory, scenario, method, results, distances):
    eps = []
    for k, (ok, d) in enumerate(zip(results, distances)):
        eps.append(
            {
                "success": ok,
                "reason": "success" if ok else "event danger_sign (danger sign)",
                "events": [] if ok else [{"t": 1.0, "event_type": "danger_sign"}],
                "hazard_min_distance": {"danger_sign": d},
                "duration": 20.0 + k,
                "path": [],
            }
        )
    data = {"scenario": scenario, "method": method, "episodes": eps}
    (directory / ("%s_%s.json" % (scenario, method))).write_text(json.dumps(data))


def test_report_table_clearance_and_differences(tmp_path):
    _cell(tmp_path, "danger_sign", "e2map", [False] + [True] * 9, [0.6] + [0.9, 0.95, 1.0] * 3)
    _cell(tmp_path, "danger_sign", "vlmaps", [False] * 10, [0.5] * 10)
    data, md = build(str(tmp_path), 7, "offline")
    cell = data["scenarios"]["danger_sign"]["e2map"]
    assert (cell["success"], cell["total"]) == (9, 10)
    assert data["seed"] == 7
    c = cell["clearance_after_first_event"]
    assert c["median_m"] == pytest.approx(0.95) and c["margin_m"] == pytest.approx(0.25) and c["episodes"] == 9
    assert "| danger_sign | - (1) | 0/10 (0) | 9/10 (9) |" in md
    assert "Every cell agrees" in md or "danger_sign / " not in md


def _ev(t, source):
    return {"t": t, "source": source, "event_type": "near_miss"}


def test_detection_precision_and_recall():
    from e2map_eval.detection import scores

    eps = [
        # a hit (0.5 s apart), a false detection, and a missed ground-truth event
        {"events": [_ev(10.0, "simulator")], "shadow_events": [_ev(10.5, "/e2map_event_detector"), _ev(3.0, "/det")]},
        {"events": [_ev(4.0, "simulator")], "shadow_events": []},
        {"events": [], "shadow_events": []},  # static room: nothing on either side
        {"events": [_ev(1.0, "simulator")]},  # recorded without the detector: not counted
    ]
    s = scores(eps)
    assert (s["true_positives"], s["detections"], s["ground_truth"], s["episodes"]) == (1, 2, 2, 3)
    assert s["precision"] == 0.5 and s["recall"] == 0.5
    assert s["episodes_with_false_events"] == 1
    # one detection cannot match two ground-truth events, and 2.5 s is too far
    s = scores([{"events": [_ev(1.0, "simulator"), _ev(1.2, "simulator")], "shadow_events": [_ev(1.1, "d")]}])
    assert (s["true_positives"], s["recall"]) == (1, 0.5)
    assert scores([{"events": [_ev(1.0, "simulator")], "shadow_events": [_ev(3.5, "d")]}])["true_positives"] == 0
    assert scores([])["precision"] is None


def test_report_puts_the_other_event_source_beside(tmp_path):
    _cell(tmp_path, "danger_sign", "e2map", [False] + [True] * 9, [0.6] + [0.9] * 9)
    other = {
        "events": "detected",
        "scenarios": {"danger_sign": {"e2map": {"success": 7, "total": 10, "failures": {"event near_miss": 3}}}},
    }
    _data, md = build(str(tmp_path), 0, "offline", "ground_truth", other)
    assert "## With events:=detected" in md
    assert "| danger_sign | E2Map | 9/10 | 7/10 | 9/10 |" in md
    want = "danger_sign / E2Map: 9 with ground_truth events (failures: event danger_sign (danger sign) x1)"
    assert want + ", 7 with detected ones (failures: event near_miss x3)." in md

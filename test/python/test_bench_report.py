"""make bench's report (tools/bench_report.py) and the README blocks it feeds
(tools/bench_docs.py): correctness failures are fatal, slow figures are reported, every
figure shows its target, and the READMEs quote one run."""

import importlib.util
import json
import os
import subprocess
import sys

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
REPORT = os.path.join(ROOT, "tools", "bench_report.py")
TARGETS = os.path.join(ROOT, "tools", "bench_targets.yaml")


def load(name):
    """tools/<name>.py as a module."""
    spec = importlib.util.spec_from_file_location(name, os.path.join(ROOT, "tools", name + ".py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def write_targets(path):
    path.write_text(
        "- {figure: speedup, target: 300, direction: '>=', kind: speed, baseline: the loop}\n"
        "- {figure: err, target: 1.0e-6, direction: '<=', kind: correctness, baseline: our field}\n"
    )


def run_report(tmp_path, results):
    (tmp_path / "bench.json").write_text(json.dumps(results))
    write_targets(tmp_path / "targets.yaml")
    args = [sys.executable, REPORT] + [str(tmp_path / n) for n in ("bench.json", "targets.yaml", "bench.md")]
    return subprocess.run(args, capture_output=True, text=True)


def test_all_targets_met_exits_zero_and_report_lists_every_figure(tmp_path):
    p = run_report(tmp_path, {"speedup": 2500.0, "err": 2.7e-7, "extra_ms": 1.5})
    assert p.returncode == 0, p.stderr
    md = (tmp_path / "bench.md").read_text()
    assert "Run: " in md and "cores" in md
    assert "| `speedup` | 2500 | >= 300 | the loop | yes |" in md
    assert "| `err` | 2.70e-07 | <= 1.00e-06 | our field | yes |" in md
    assert "| `extra_ms` | 1.5 |  |  |  |" in md


def test_slow_figure_is_reported_not_fatal(tmp_path):
    p = run_report(tmp_path, {"speedup": 120.0, "err": 0.0})
    assert p.returncode == 0
    assert "below target" in p.stdout and "speedup" in p.stdout
    assert "| `speedup` | 120 | >= 300 | the loop | no |" in (tmp_path / "bench.md").read_text()


def test_missed_aim_is_reported_not_fatal(tmp_path):
    (tmp_path / "bench.json").write_text(json.dumps({"recall": 0.5}))
    (tmp_path / "targets.yaml").write_text(
        "- {figure: recall, target: 0.9, direction: '>=', kind: aim, baseline: truth}\n"
    )
    args = [sys.executable, REPORT] + [str(tmp_path / n) for n in ("bench.json", "targets.yaml", "bench.md")]
    p = subprocess.run(args, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert "below target" in p.stdout and "recall" in p.stdout


def test_failed_or_missing_correctness_check_is_fatal(tmp_path):
    p = run_report(tmp_path, {"speedup": 2500.0, "err": 0.01})
    assert p.returncode == 1
    assert "err" in p.stderr
    assert "| FAIL |" in (tmp_path / "bench.md").read_text()
    p = run_report(tmp_path, {"speedup": 2500.0})
    assert p.returncode == 1
    assert "| `err` | missing |" in (tmp_path / "bench.md").read_text()


def test_repository_targets_load_and_name_the_issue_figures():
    targets = load("bench_report").load_targets(TARGETS)
    for name in ("emotion_speedup_vs_authors", "emotion_speedup_vs_numpy", "emotion_authors_check_max_rel_err"):
        assert name in targets
    assert targets["emotion_authors_check_max_rel_err"]["kind"] == "correctness"


def test_malformed_target_is_refused(tmp_path):
    (tmp_path / "t.yaml").write_text("- {figure: x, target: 1, direction: '>', kind: speed}\n")
    with pytest.raises(ValueError, match="direction"):
        load("bench_report").load_targets(str(tmp_path / "t.yaml"))


REPORT_MD = """# Benchmark figures

Run: 2026-12-17 12:00 UTC on Test CPU, 2 cores, Linux 6 (`make bench`, results/bench.json)

| figure | value | target | baseline | pass |
|---|---|---|---|---|
| `a_ms` | 1 | <= 3 |  | yes |
| `b_speedup` | 10 | >= 2 | A* | yes |
| `b_count` | 7 |  |  |  |
| `c_other` | 5 |  |  |  |
"""


def test_block_is_regenerated_with_the_rows_its_spec_selects():
    docs = load("bench_docs")
    run, header, rows = docs.parse_report(REPORT_MD)
    text = "intro\n<!-- bench-figures: targets c_other -->\nold | table\n<!-- /bench-figures -->\nafter\n"
    new = docs.rewrite(text, run, header, rows)
    assert "old | table" not in new
    assert "2026-12-17 12:00 UTC on Test CPU" in new
    assert "`a_ms`" in new and "`b_speedup`" in new and "`c_other`" in new and "`b_count`" not in new
    assert new.startswith("intro\n") and new.endswith("<!-- /bench-figures -->\nafter\n")
    assert docs.rewrite(new, run, header, rows) == new
    prefixed = docs.rewrite("<!-- bench-figures: b_* -->\n<!-- /bench-figures -->", run, header, rows)
    assert "`b_count`" in prefixed and "`a_ms`" not in prefixed


def test_unclosed_block_is_refused():
    docs = load("bench_docs")
    with pytest.raises(ValueError, match="no"):
        docs.rewrite("<!-- bench-figures: targets -->\nrest\n", *docs.parse_report(REPORT_MD))


def test_readmes_quote_one_run_and_agree_on_every_figure():
    docs = load("bench_docs")
    runs, values = set(), {}
    for path in docs.readmes():
        with open(path) as fh:
            lines = fh.read().splitlines()
        inside = False
        for line in lines:
            if line.startswith(docs.BEGIN):
                inside = True
            elif line.strip() == docs.END:
                inside = False
            elif inside and line.startswith("Generated by"):
                runs.add(line)
            elif inside and line.startswith("| `"):
                cells = [c.strip() for c in line.strip("|").split("|")]
                values.setdefault(cells[0], set()).add(cells[1])
    assert len(runs) <= 1, runs
    assert all(len(v) == 1 for v in values.values()), values


def test_e2e_percentile_and_clearance():
    spec = importlib.util.spec_from_file_location("bench_e2e", os.path.join(ROOT, "test", "bench", "bench_e2e.py"))
    e2e = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(e2e)
    values = list(range(1, 101))
    assert e2e.percentile(values, 50) == 50 and e2e.percentile(values, 99) == 99 and e2e.percentile([7], 99) == 7

    class P:
        def __init__(self, x, y):
            self.pose = type("Pose", (), {"position": type("Pt", (), {"x": x, "y": y})})

    path = type("Path", (), {"poses": [P(1.0, 2.6), P(3.2, 2.6)]})
    assert abs(e2e.clearance(path) - 0.35) < 1e-9

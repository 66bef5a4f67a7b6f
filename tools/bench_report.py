#!/usr/bin/env python3
"""Checks the merged benchmark figures against their targets and writes the report.

usage: bench_report.py RESULTS.json TARGETS.yaml REPORT.md

Prints one table (figure, value, target, baseline, pass) and writes the same rows to
REPORT.md with the date and machine of the run; tools/bench_docs.py copies them into the
READMEs. Exit status 1 when a correctness figure fails its target or is missing (a slow
figure is reported as "no", never fatal: shared machines are noisy), 2 on unusable input.
"""

import datetime
import json
import os
import platform
import sys

import yaml

DIRECTIONS = (">=", "<=")
KINDS = ("speed", "aim", "correctness")  # aim: a quality figure reported against its aim, not fatal
RUN_PREFIX = "Run: "


def load_targets(path):
    """The target table as {figure: entry}; raises ValueError naming a malformed entry."""
    with open(path) as fh:
        entries = yaml.safe_load(fh) or []
    targets = {}
    for i, e in enumerate(entries):
        where = "%s entry %d" % (path, i + 1)
        if not isinstance(e, dict) or not isinstance(e.get("figure"), str):
            raise ValueError("%s: needs a figure name" % where)
        if e.get("direction") not in DIRECTIONS or e.get("kind") not in KINDS:
            raise ValueError("%s (%s): direction must be one of %s, kind one of %s" % (where, e["figure"], DIRECTIONS,
                                                                                        KINDS))  # fmt: skip
        if not isinstance(e.get("target"), (int, float)) or isinstance(e.get("target"), bool):
            raise ValueError("%s (%s): target must be a number" % (where, e["figure"]))
        if e["figure"] in targets:
            raise ValueError("%s: %s listed twice" % (where, e["figure"]))
        targets[e["figure"]] = dict(e, baseline=e.get("baseline") or "")
    return targets


def format_number(v):
    """A figure as the report shows it: six significant digits, tiny values in e-notation."""
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return str(v)
    if isinstance(v, int):
        return str(v)
    if v != 0.0 and abs(v) < 1e-3:
        return "%.2e" % v
    return format(v, ".6g")


def meets(value, entry):
    """True when value is on the right side of the entry's target."""
    return value >= entry["target"] if entry["direction"] == ">=" else value <= entry["target"]


def evaluate(results, targets):
    """Rows (dicts: figure, value, target, baseline, kind, passed) for every figure in the
    results and every target; passed is True/False, or None for a figure without target.
    A target whose figure is missing gives value "missing" and passed False."""
    rows = []
    for name in sorted(set(results) | set(targets)):
        entry = targets.get(name)
        row = {"figure": name, "value": results.get(name, "missing"), "kind": "", "target": "", "baseline": ""}
        row["passed"] = None
        if entry:
            row.update(kind=entry["kind"], baseline=entry["baseline"])
            row["target"] = "%s %s" % (entry["direction"], format_number(entry["target"]))
            value = results.get(name)
            row["passed"] = isinstance(value, (int, float)) and not isinstance(value, bool) and meets(value, entry)
        rows.append(row)
    return rows


def pass_text(row):
    """The pass column: yes / no / FAIL (a failed correctness check) / empty without target."""
    if row["passed"] is None:
        return ""
    if row["passed"]:
        return "yes"
    return "FAIL" if row["kind"] == "correctness" else "no"


def markdown_table(rows):
    """The rows as a Markdown table (figure, value, target, baseline, pass)."""
    lines = ["| figure | value | target | baseline | pass |", "|---|---|---|---|---|"]
    for r in rows:
        cells = ["`%s`" % r["figure"], format_number(r["value"]), r["target"], r["baseline"], pass_text(r)]
        lines.append("| " + " | ".join(c.replace("|", "/") for c in cells) + " |")
    return "\n".join(lines) + "\n"


def machine():
    """CPU model, core count, OS and Python of this machine (no host name)."""
    model = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return "%s, %d cores, %s %s" % (model, os.cpu_count() or 0, platform.system(), platform.release())


def report_text(rows, when, where):
    """The whole results/bench.md."""
    head = "# Benchmark figures\n\n%s%s on %s (`make bench`, results/bench.json)\n\n" % (RUN_PREFIX, when, where)
    return head + markdown_table(rows)


def main(argv):
    if len(argv) != 4:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    results_path, targets_path, report_path = argv[1:]
    try:
        with open(results_path) as fh:
            results = json.load(fh)
        targets = load_targets(targets_path)
    except (OSError, ValueError) as e:
        print("bench_report: %s" % e, file=sys.stderr)
        return 2
    rows = evaluate(results, targets)
    print("[bench] %-44s %-14s %-10s %-5s %s" % ("figure", "value", "target", "pass", "baseline"))
    for r in rows:
        print("  %-50s %-14s %-10s %-5s %s" % (r["figure"], format_number(r["value"]), r["target"], pass_text(r),
                                               r["baseline"]))  # fmt: skip
    # the run's time is when its results were written, so re-checking old results against
    # changed targets does not date them anew
    mtime = os.path.getmtime(results_path)
    when = datetime.datetime.fromtimestamp(mtime, datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    with open(report_path, "w") as fh:
        fh.write(report_text(rows, when, machine()))
    failed = [r["figure"] for r in rows if r["passed"] is False and r["kind"] == "correctness"]
    slow = [r["figure"] for r in rows if r["passed"] is False and r["kind"] in ("speed", "aim")]
    if slow:
        print("[bench] below target (reported, not fatal): %s" % ", ".join(slow))
    if failed:
        print("[bench] correctness checks FAILED: %s" % ", ".join(failed), file=sys.stderr)
        return 1
    print("[bench] %s written; every correctness check passed" % report_path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

#!/usr/bin/env python3
"""Counts test cases in the JUnit XML files under a results directory and prints
'N passed, N failed' (plus skipped). Exit status 1 on any failure or if nothing ran.

rostest writes two files per .test: the test node's own results and a rostest-*.xml
summary that repeats them; the summary is used only when the node wrote nothing
(a crashed or timed-out test node), so nothing is counted twice and nothing is lost.
"""

import os
import sys
import xml.etree.ElementTree as ET


def cases(path):
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError) as exc:
        return None, str(exc)
    out = []
    for case in root.iter("testcase"):
        name = "%s.%s" % (case.get("classname", ""), case.get("name", ""))
        if case.find("failure") is not None or case.find("error") is not None:
            out.append((name, "failed"))
        elif case.find("skipped") is not None:
            out.append((name, "skipped"))
        else:
            out.append((name, "passed"))
    return out, None


def main(results):
    counts = {"passed": 0, "failed": 0, "skipped": 0}
    failures = []
    files = []
    for dirpath, _, names in os.walk(results):
        files += [os.path.join(dirpath, n) for n in names if n.endswith(".xml")]

    def summary(f):
        return os.path.basename(f).startswith("rostest-")

    # Test nodes' own files first, then the rostest summaries, of which only failures count
    # (a test node that crashed or timed out before writing results of its own).
    for f in sorted(files, key=lambda f: (summary(f), f)):
        got, err = cases(f)
        if got is None:
            counts["failed"] += 1
            failures.append("%s: unreadable results (%s)" % (f, err))
            continue
        for name, state in got:
            if summary(f) and state != "failed":
                continue
            counts[state] += 1
            if state == "failed":
                failures.append("%s (%s)" % (name, os.path.relpath(f, results)))
    for line in failures:
        print("FAILED: " + line)
    line = "%d passed, %d failed" % (counts["passed"], counts["failed"])
    if counts["skipped"]:
        line += ", %d skipped" % counts["skipped"]
    print(line)
    return 1 if counts["failed"] or counts["passed"] == 0 else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else ".build/test_results"))

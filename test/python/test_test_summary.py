"""tools/test_summary.py: the closing line 'N passed, N failed' that CI reads."""

import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "tools", "test_summary.py")

NODE_XML = """<?xml version="1.0" encoding="utf-8"?>
<testsuite errors="0" failures="1" name="s" tests="3"><testcase classname="T" name="test_bad">
<failure type="AssertionError">1 != 2</failure></testcase>
<testcase classname="T" name="test_ok"/><testcase classname="T" name="test_skip"><skipped/></testcase></testsuite>"""
# rostest's summary of a node that wrote results: no failure of its own, not counted again
SUMMARY_OK_XML = """<?xml version="1.0" encoding="utf-8"?>
<testsuite errors="0" failures="0" name="s" tests="1">
<testcase classname="rostest.runner.RosTest" name="testa"/></testsuite>"""
# rostest's summary of a node that crashed before writing results
SUMMARY_CRASH_XML = """<?xml version="1.0" encoding="utf-8"?>
<testsuite errors="0" failures="1" name="s" tests="1"><testcase classname="rostest.runner.RosTest" name="testcrash">
<failure type="AssertionError">test [crash] did not generate test results</failure></testcase></testsuite>"""


def run(tmp_path, files):
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    p = subprocess.run([sys.executable, SCRIPT, str(tmp_path)], stdout=subprocess.PIPE, universal_newlines=True)
    return p.returncode, p.stdout.strip().splitlines()


def test_counts_node_results_once_and_crashed_nodes_as_failures(tmp_path):
    code, lines = run(
        tmp_path,
        {"rosunit-a.xml": NODE_XML, "rostest-test_a.xml": SUMMARY_OK_XML, "rostest-test_crash.xml": SUMMARY_CRASH_XML},
    )
    assert lines[-1] == "1 passed, 2 failed, 1 skipped"
    assert lines[0] == "FAILED: T.test_bad (rosunit-a.xml)"
    assert lines[1] == "FAILED: rostest.runner.RosTest.testcrash (rostest-test_crash.xml)"
    assert code == 1


def test_all_passing_exits_zero_and_nothing_run_fails(tmp_path):
    ok = NODE_XML.replace('<failure type="AssertionError">1 != 2</failure>', "")
    code, lines = run(tmp_path, {"gtest-x.xml": ok})
    assert (code, lines[-1]) == (0, "2 passed, 0 failed, 1 skipped")
    empty = tmp_path / "empty"
    empty.mkdir()
    code, lines = run(empty, {})
    assert (code, lines[-1]) == (1, "0 passed, 0 failed")


def test_unreadable_results_count_as_a_failure(tmp_path):
    code, lines = run(tmp_path, {"gtest-broken.xml": "<testsuite"})
    assert code == 1 and lines[-1] == "0 passed, 1 failed"

"""tools/check_lengths.py: file and function length limits of make lint, with the allowlist."""

import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "tools", "check_lengths.py")


def cpp_function(name, body_lines):
    """A C++ function of body_lines + 4 lines (signature, braces, return)."""
    body = "".join("  x += %d;\n" % i for i in range(body_lines))
    return "int %s(int x)\n{\n%s  return x;\n}\n" % (name, body)


def py_function(name, body_lines):
    """A Python function of body_lines + 2 lines."""
    body = "".join("    x += %d\n" % i for i in range(body_lines))
    return "def %s(x):\n%s    return x\n" % (name, body)


def shell_function(name, body_lines):
    """A shell function of body_lines + 2 lines."""
    body = "".join("  echo %d\n" % i for i in range(body_lines))
    return "%s() {\n%s}\n" % (name, body)


def cmake_function(name, body_lines):
    """A CMake function of body_lines + 2 lines."""
    body = "".join('  message(STATUS "%d")\n' % i for i in range(body_lines))
    return "function(%s arg)\n%sendfunction()\n" % (name, body)


def run(tmp_path, files, allowlist=None, *extra):
    """Writes `files` ({relative path: text}) under tmp_path and runs the checker on them."""
    for name, text in files.items():
        path = tmp_path / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    args = [sys.executable, SCRIPT, "--root", str(tmp_path), "--allowlist", str(tmp_path / "allow.txt")]
    (tmp_path / "allow.txt").write_text(allowlist or "")
    p = subprocess.run(args + list(extra) + sorted(files), stdout=subprocess.PIPE, universal_newlines=True)
    return p.returncode, p.stdout.strip().splitlines()


def test_files_and_functions_within_the_limits_pass(tmp_path):
    files = {
        "a.cpp": cpp_function("ok", 76),  # 80 lines: at the limit
        "b.py": py_function("ok", 78),  # 80 lines
        "c.sh": "#!/bin/bash\n" + shell_function("ok", 78),  # function of 80 lines
        "CMakeLists.txt": cmake_function("ok", 78),
        "long_ok.hpp": "// line\n" * 500,
    }
    code, out = run(tmp_path, files)
    assert code == 0, out
    assert out == []


def test_long_functions_are_flagged_in_every_language(tmp_path):
    files = {
        "src/a.cpp": "#include <x>\n" + cpp_function("tooLong", 77),  # 81 lines, from line 2
        "b.py": py_function("too_long", 79) + py_function("short", 3),
        "c.sh": "#!/bin/bash\nset -e\n" + shell_function("too_long", 79),
        "d.cmake": cmake_function("too_long", 79),
    }
    code, out = run(tmp_path, files)
    assert code == 1
    assert "b.py:1: function too_long has 81 lines (limit 80)" in out
    assert "c.sh:3: function too_long has 81 lines (limit 80)" in out
    assert "d.cmake:1: function too_long has 81 lines (limit 80)" in out
    assert "src/a.cpp:2: function tooLong has 81 lines (limit 80)" in out
    assert not any("short" in line for line in out)
    assert out[-1].startswith("check_lengths: 4 over the limits")


def test_long_files_are_flagged_and_suffixless_scripts_are_read_by_their_shebang(tmp_path):
    node = "#!/usr/bin/env python3\n" + py_function("main", 85)
    files = {
        "x.hpp": "// line\n" * 501,
        "nodes/node": node,  # a ROS node script without suffix
        "notes.txt": "text\n" * 900,  # not a source file
        "tool": "#!/usr/bin/env bash\n" + "echo\n" * 600,
    }
    code, out = run(tmp_path, files)
    assert code == 1
    assert "x.hpp:1: file has 501 lines (limit 500)" in out
    assert "tool:1: file has 601 lines (limit 500)" in out
    assert "nodes/node:2: function main has 87 lines (limit 80)" in out
    assert not any("notes.txt" in line for line in out)


def test_allowlist_covers_files_and_functions_and_reports_stale_entries(tmp_path):
    files = {
        "big.cpp": "namespace e2map\n{\nclass A\n{\n};\n"
        + "int A::"
        + cpp_function("run", 90)[4:]  # e2map::A::run, 94 lines
        + "// filler\n" * 420
        + "}  // namespace e2map\n",
        "t.cpp": "TEST(Suite, LongCase)\n{\n" + "  EXPECT_TRUE(true);\n" * 85 + "}\n",
        "small.py": py_function("f", 2),
    }
    allow = (
        "# comment line\n"
        "big.cpp  one big file, on purpose   # trailing comment\n"
        "big.cpp:A::run  a long function\n"
        "t.cpp:Suite.LongCase  a long gtest case\n"
        "small.py:f  no longer needed\n"
    )
    code, out = run(tmp_path, files, allow)
    assert code == 0, out
    assert len(out) == 1 and out[0].startswith("note: ") and "small.py:f is within the limits" in out[0]


def test_allowlist_entries_need_a_reason_and_match_only_their_file(tmp_path):
    files = {"a.py": py_function("long", 90), "b.py": py_function("long", 90)}
    code, out = run(tmp_path, files, "a.py:long\nb.py:other  wrong function\n")
    assert code == 1
    assert any("allow.txt:1: entry 'a.py:long' has no reason" in line for line in out)
    assert "a.py:1: function long has 92 lines (limit 80)" in out
    assert "b.py:1: function long has 92 lines (limit 80)" in out


def test_limits_can_be_changed_on_the_command_line(tmp_path):
    files = {"a.py": py_function("f", 10) + "\n" * 5}
    code, out = run(tmp_path, files, None, "--max-function-lines", "5", "--max-file-lines", "12")
    assert code == 1
    assert "a.py:1: file has 17 lines (limit 12)" in out
    assert "a.py:1: function f has 12 lines (limit 5)" in out

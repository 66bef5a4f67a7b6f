#!/usr/bin/env python3
"""Length limits of the stack's sources: no file over 500 lines, no function over 80 lines.

Checks C++ (.cpp .hpp .h .cc), Python (.py and scripts with a python shebang, e.g. the
ROS nodes), shell (.sh and scripts with a sh/bash shebang) and CMake (CMakeLists.txt,
.cmake) files. Function lengths are first-to-last line, as `lizard -L` counts them:
lizard parses C++ and Python; shell functions (`name() {` ... `}`) and CMake
function()/macro() blocks are found by their start and end lines.

Exceptions live in an allowlist (default tools/length_allowlist.txt), one a line:
    path                  reason     the file may be longer than the file limit
    path:function         reason     that function may be longer than the function limit
`function` is the name lizard reports (`ns::Class::method` in C++, `method` in Python,
`Suite.Case` for a gtest case) or a tail of it after a `::` or `.` (`Class::method`).
Every entry needs a reason; `#` starts a comment. Entries that are no longer needed are
reported as notes, not failures.

usage: check_lengths.py [--allowlist FILE] [--max-file-lines N] [--max-function-lines N]
                        [--root DIR] [FILE ...]      (no FILE: every file git tracks)
Exit status 1 if a limit is exceeded or the allowlist is malformed.
"""

import argparse
import os
import re
import subprocess
import sys
from typing import Dict, List, NamedTuple, Optional, Set, Tuple

MAX_FILE_LINES = 500
MAX_FUNCTION_LINES = 80
DEFAULT_ALLOWLIST = os.path.join("tools", "length_allowlist.txt")

CPP_SUFFIXES = (".cpp", ".hpp", ".h", ".cc")
SHELL_SUFFIXES = (".sh", ".bash")


class Function(NamedTuple):
    name: str
    start: int
    end: int

    @property
    def length(self) -> int:
        return self.end - self.start + 1


class Finding(NamedTuple):
    path: str
    line: int
    message: str
    key: Tuple[str, Optional[str]]  # (path, function or None): what an allowlist entry names


def file_kind(path: str, first_line: str) -> Optional[str]:
    """'cpp', 'python', 'shell', 'cmake' or None (not checked)."""
    base = os.path.basename(path)
    if path.endswith(CPP_SUFFIXES):
        return "cpp"
    if path.endswith(".py"):
        return "python"
    if path.endswith(SHELL_SUFFIXES):
        return "shell"
    if base == "CMakeLists.txt" or path.endswith(".cmake"):
        return "cmake"
    if first_line.startswith("#!"):
        if "python" in first_line:
            return "python"
        if re.search(r"\b(ba)?sh\b", first_line):
            return "shell"
    return None


def lizard_functions(path: str, text: str, kind: str) -> List[Function]:
    """Functions of a C++ or Python source, by lizard (suffix-less scripts read as Python)."""
    import lizard  # only needed for C++ and Python

    name = path if kind != "python" or path.endswith(".py") else path + ".py"
    info = lizard.analyze_file.analyze_source_code(name, text)
    return [Function(function_name(f.name, f.long_name), f.start_line, f.end_line) for f in info.function_list]


GTEST_MACROS = ("TEST", "TEST_F", "TEST_P", "TYPED_TEST", "TYPED_TEST_P")


def function_name(name: str, long_name: str) -> str:
    """lizard's name, except gtest cases: `TEST(Suite, Case)` -> `Suite.Case` (gtest's own name)."""
    if name in GTEST_MACROS:
        m = re.match(r"\w+\(\s*(\w+)\s*,\s*(\w+)\s*\)", long_name)
        if m:
            return "%s.%s" % (m.group(1), m.group(2))
    return name


SHELL_FUNC = re.compile(r"^(\s*)(?:function\s+)?([A-Za-z_][\w:-]*)\s*\(\s*\)\s*\{?\s*(?:#.*)?$")
CMAKE_START = re.compile(r"^\s*(function|macro)\s*\(\s*([\w-]+)", re.IGNORECASE)
CMAKE_END = re.compile(r"^\s*end(function|macro)\s*\(", re.IGNORECASE)


def shell_functions(lines: List[str]) -> List[Function]:
    """`name() {` ... `}` blocks; the closing brace is the first `}` line at the same indent."""
    out = []
    for i, line in enumerate(lines):
        m = SHELL_FUNC.match(line)
        if not m:
            continue
        close = re.compile(r"^" + re.escape(m.group(1)) + r"\}")
        for j in range(i + 1, len(lines)):
            if close.match(lines[j]):
                out.append(Function(m.group(2), i + 1, j + 1))
                break
    return out


def cmake_functions(lines: List[str]) -> List[Function]:
    """function(name ...) ... endfunction() and macro() ... endmacro() blocks."""
    out = []
    start = None
    for i, line in enumerate(lines):
        m = CMAKE_START.match(line)
        if m and start is None:
            start = (m.group(2), i + 1)
        elif CMAKE_END.match(line) and start is not None:
            out.append(Function(start[0], start[1], i + 1))
            start = None
    return out


def functions_of(path: str, text: str, kind: str) -> List[Function]:
    if kind in ("cpp", "python"):
        return lizard_functions(path, text, kind)
    lines = text.splitlines()
    if kind == "shell":
        return shell_functions(lines)
    return cmake_functions(lines)


def check_file(path: str, root: str, max_file: int, max_function: int) -> List[Finding]:
    """Findings of one file (path relative to root); [] for files that are not checked."""
    full = os.path.join(root, path)
    kind = file_kind(path, "")
    if kind is None and "." not in os.path.basename(path):  # a script? look at its shebang
        try:
            with open(full, "rb") as f:
                kind = file_kind(path, f.readline(200).decode("utf-8", "replace"))
        except OSError:
            return []
    if kind is None:
        return []
    try:
        with open(full, encoding="utf-8") as f:
            text = f.read()
    except (OSError, UnicodeDecodeError):
        return []
    lines = text.splitlines()
    findings = []
    if len(lines) > max_file:
        findings.append(Finding(path, 1, "file has %d lines (limit %d)" % (len(lines), max_file), (path, None)))
    for fn in functions_of(path, text, kind):
        if fn.length > max_function:
            msg = "function %s has %d lines (limit %d)" % (fn.name, fn.length, max_function)
            findings.append(Finding(path, fn.start, msg, (path, fn.name)))
    return findings


def read_allowlist(path: str) -> Tuple[Dict[Tuple[str, Optional[str]], int], List[str]]:
    """{(path, function or None): line number} and the list of format errors."""
    entries: Dict[Tuple[str, Optional[str]], int] = {}
    errors = []
    if not os.path.exists(path):
        return entries, errors
    with open(path, encoding="utf-8") as f:
        for number, raw in enumerate(f, 1):
            line = raw.split("#", 1)[0].strip()
            if not line:
                continue
            parts = line.split(None, 1)
            if len(parts) < 2:
                errors.append("%s:%d: entry '%s' has no reason" % (path, number, parts[0]))
                continue
            target = parts[0]
            file_part, sep, function = target.partition(":")
            entries[(file_part, function if sep else None)] = number
    return entries, errors


def allowed(finding: Finding, entries: Dict[Tuple[str, Optional[str]], int]) -> Optional[Tuple[str, Optional[str]]]:
    """The allowlist entry that covers a finding, if any."""
    path, function = finding.key
    if function is None:
        return finding.key if finding.key in entries else None
    for entry_path, name in entries:
        if (
            entry_path == path
            and name is not None
            and (function == name or function.endswith("::" + name) or function.endswith("." + name))
        ):
            return (entry_path, name)
    return None


def tracked_files(root: str) -> List[str]:
    out = subprocess.run(
        ["git", "ls-files", "--cached", "--others", "--exclude-standard"],
        cwd=root,
        check=True,
        stdout=subprocess.PIPE,
        universal_newlines=True,
    )
    return [p for p in out.stdout.splitlines() if p]


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument(
        "files", nargs="*", help="files relative to --root (default: the files git tracks or would add)"
    )
    parser.add_argument("--root", default=".", help="directory the paths are relative to")
    parser.add_argument("--allowlist", default=None, help="default: <root>/" + DEFAULT_ALLOWLIST)
    parser.add_argument("--max-file-lines", type=int, default=MAX_FILE_LINES)
    parser.add_argument("--max-function-lines", type=int, default=MAX_FUNCTION_LINES)
    args = parser.parse_args(argv)

    allowlist = args.allowlist or os.path.join(args.root, DEFAULT_ALLOWLIST)
    entries, errors = read_allowlist(allowlist)
    files = args.files or tracked_files(args.root)
    used: Set[Tuple[str, Optional[str]]] = set()
    failures = []
    for path in files:
        for finding in check_file(path, args.root, args.max_file_lines, args.max_function_lines):
            entry = allowed(finding, entries)
            if entry is None:
                failures.append(finding)
            else:
                used.add(entry)
    for error in errors:
        print(error)
    for finding in failures:
        print("%s:%d: %s" % (finding.path, finding.line, finding.message))
    checked = set(files)
    for (path, function), number in sorted(entries.items(), key=lambda e: e[1]):
        if (path, function) not in used and (not args.files or path in checked):
            target = path + (":" + function if function else "")
            print("note: %s:%d: %s is within the limits now (or gone); drop the entry" % (allowlist, number, target))
    if failures or errors:
        print(
            "check_lengths: %d over the limits (file %d lines, function %d lines), %d allowlist errors"
            % (len(failures), args.max_file_lines, args.max_function_lines, len(errors))
        )
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Instruction files: one instruction per line, UTF-8; `#` starts a comment line. An empty
line inside the file is an error (it would silently shift the pairing of instructions and
episodes); trailing blank lines at the end of the file are allowed."""

import os


class InstructionFileError(ValueError):
    """A missing or malformed instruction file; the message names the file and the line."""


def default_dir():
    """config/eval/instructions/ of this checkout."""
    here = os.path.dirname(os.path.abspath(__file__))
    return os.path.normpath(os.path.join(here, "..", "..", "..", "config", "eval", "instructions"))


def instruction_path(scenario, directory=""):
    """<directory or the defaults>/<scenario>.txt."""
    return os.path.join(directory or default_dir(), scenario + ".txt")


def read_instructions(path, max_length=2000):
    """The instructions of a file, in order; InstructionFileError if the file is missing,
    empty, has an empty line before its last instruction, or a line over max_length."""
    try:
        with open(path, encoding="utf-8") as f:
            lines = f.read().splitlines()
    except FileNotFoundError:
        raise InstructionFileError("%s: no such instruction file" % path) from None
    except (OSError, UnicodeDecodeError) as e:
        raise InstructionFileError("%s: cannot read: %s" % (path, e)) from None
    while lines and not lines[-1].strip():
        lines.pop()
    out = []
    for n, line in enumerate(lines, 1):
        text = line.strip()
        if text.startswith("#"):
            continue
        if not text:
            raise InstructionFileError("%s:%d: empty line (one instruction per line)" % (path, n))
        if len(text) > max_length:
            raise InstructionFileError("%s:%d: instruction longer than %d characters" % (path, n, max_length))
        out.append(text)
    if not out:
        raise InstructionFileError("%s: no instruction in the file" % path)
    return out

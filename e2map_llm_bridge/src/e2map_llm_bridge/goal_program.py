"""The goal program: a strict, never-executed subset of Python.

A goal selector's answer (from a model or the offline rule parser) is a sequence of
calls to the six goal APIs of E2Map (Kim et al. 2024, Sec. III-B), one per line::

    go_to("picture")
    go_bottom_of("chair")
    go_between("table", "sofa")

:func:`parse_goal_program` parses it with :mod:`ast` and accepts only expression
statements that are calls of those six names with string-literal arguments of the
right arity. Everything else (imports, attributes, loops, assignments, other names,
keyword arguments, starred arguments, f-strings, non-string literals, too many goals,
huge answers, object names over 64 characters or with control / bidirectional /
zero-width characters) is refused with a :class:`ProgramError` naming what was found.
Nothing is ever evaluated. The answer may sit inside a Markdown code fence with prose
around it. :func:`check_calls` puts calls made elsewhere (the offline parser) through the
same checker, so every plan, offline or from a model, passes one validation path.
"""

import ast
import re
import unicodedata
from typing import List, Tuple

from .errors import ProgramError

#: API name -> number of object arguments.
GOAL_APIS = {
    "go_to": 1,
    "go_left_of": 1,
    "go_right_of": 1,
    "go_top_of": 1,
    "go_bottom_of": 1,
    "go_between": 2,
}

#: Longest accepted object word(s) [characters].
MAX_OBJECT_CHARS = 64
#: Longest accepted instruction [characters]; longer ones are refused unread.
MAX_INSTRUCTION_CHARS = 1000
#: Error messages quote at most this many characters of an input.
QUOTE_CHARS = 200


def quote_input(text, limit=QUOTE_CHARS):
    """``repr`` of at most ``limit`` characters of ``text`` (control characters escaped),
    with the full length when it was cut: for error messages about user or model input."""
    text = str(text)
    if len(text) <= limit:
        return repr(text)
    return "%r... (%d characters)" % (text[:limit], len(text))


def hostile_character(text):
    """The first control, format (bidirectional override, zero-width) or unassigned
    character of ``text`` as ``U+XXXX``, or None. Tab, newline and CR count as spaces."""
    for ch in str(text):
        if ch in "\t\n\r":
            continue
        if unicodedata.category(ch) in ("Cc", "Cf", "Cn", "Co", "Cs", "Zl", "Zp"):
            return "U+%04X" % ord(ch)
    return None


_FENCE = re.compile(r"```[ \t]*([A-Za-z0-9_+-]*)[ \t]*\n(.*?)```", re.S)
_CALL_LINE = re.compile(r"^\s*[A-Za-z_][A-Za-z0-9_.]*\s*\(.*\)\s*;?\s*$")

Call = Tuple[str, List[str]]


_CODE_LINE = re.compile(
    r"^\s*(?:import\b|from\s+\S+\s+import\b|(?:for|while|def|class|with|try|if|elif|else|except|finally|return|"
    r"yield|lambda|raise|global|nonlocal|del|assert|async|await|exec|eval|print)\b|[A-Za-z_][\w.\[\]'\"]*\s*"
    r"(?:[-+*/%&|^@]|//|<<|>>|\*\*)?=(?!=)|\s+\S|@)"
)


def _extract_code(text):
    """The code part of an answer: the first fenced block if any; else the whole text if it
    parses as Python; else the span from the first to the last line that looks like code
    (calls, imports, loops, assignments, ...), so prose before and after is dropped but
    code in between is still seen (and refused if it is not a goal call)."""
    blocks = _FENCE.findall(text)
    if blocks:
        code_blocks = [b for lang, b in blocks if lang.lower() in ("", "python", "py", "python3")]
        return (code_blocks or [blocks[0][1]])[0]
    if "```" in text:
        raise ProgramError("unterminated code fence in the answer")
    try:
        ast.parse(text.strip(), mode="exec")
        return text
    except (SyntaxError, ValueError, MemoryError, RecursionError):
        pass
    lines = text.splitlines()
    idx = [i for i, ln in enumerate(lines) if _CALL_LINE.match(ln) or (ln.strip() and _CODE_LINE.match(ln))]
    calls = [i for i in idx if _CALL_LINE.match(lines[i])]
    if calls:
        return "\n".join(lines[idx[0] : idx[-1] + 1])
    return text


def _describe(node):
    """A short name for an AST node, for error messages."""
    if isinstance(node, ast.Import):
        return "an import of %s" % ", ".join(a.name for a in node.names)
    if isinstance(node, ast.ImportFrom):
        return "an import from %s" % (node.module or ".")
    if isinstance(node, ast.Attribute):
        return "an attribute access .%s" % node.attr
    if isinstance(node, ast.Name):
        return "the name %s" % node.id
    return "a %s" % type(node).__name__.lower().replace("functiondef", "function definition")


def _string_value(node):
    """The value of a plain string literal node, or None."""
    if isinstance(node, ast.Constant) and isinstance(node.value, str):  # Python >= 3.8 parses literals as Constant
        return node.value
    return None


def parse_goal_program(text, max_goals=8, max_chars=4000):
    """Validate a goal program and return its calls ``[(api, [object, ...]), ...]``.

    Raises ProgramError (with a message naming what was found) for anything but a
    sequence of 1..max_goals calls of the six goal APIs with string-literal arguments.
    """
    if text is None or not str(text).strip():
        raise ProgramError("empty answer: no goal program")
    text = str(text)
    if len(text) > max_chars:
        raise ProgramError("answer too long (%d characters > %d): refused unparsed" % (len(text), max_chars))
    code = _extract_code(text).strip()
    if not code:
        raise ProgramError("empty code block: no goal program")
    if "__" in code:
        raise ProgramError("dunder name (%s) found: refused" % re.search(r"\w*__\w*", code).group(0))
    try:
        tree = ast.parse(code, mode="exec")
    except SyntaxError as e:
        raise ProgramError("not a goal program (syntax error at line %s: %s)" % (e.lineno, e.msg))
    except (ValueError, MemoryError, RecursionError) as e:
        raise ProgramError("not a goal program (%s)" % type(e).__name__)
    calls = []
    for stmt in tree.body:
        if not isinstance(stmt, ast.Expr):
            raise ProgramError("only goal API calls are allowed, found %s at line %d" % (_describe(stmt), stmt.lineno))
        call = stmt.value
        if not isinstance(call, ast.Call):
            raise ProgramError("only goal API calls are allowed, found %s at line %d" % (_describe(call), stmt.lineno))
        if not isinstance(call.func, ast.Name):
            raise ProgramError(
                "only plain goal API names may be called, found %s at line %d" % (_describe(call.func), stmt.lineno)
            )
        name = call.func.id
        if name not in GOAL_APIS:
            raise ProgramError(
                "unknown function %s at line %d (allowed: %s)" % (name, stmt.lineno, ", ".join(GOAL_APIS))
            )
        if call.keywords:
            kw = call.keywords[0]
            raise ProgramError(
                "keyword argument %s in %s at line %d: only positional string literals"
                % (kw.arg if kw.arg else "**", name, stmt.lineno)
            )
        args = []
        for a in call.args:
            v = _string_value(a)
            if v is None:
                raise ProgramError(
                    "argument of %s at line %d is %s, not a string literal" % (name, stmt.lineno, _describe(a))
                )
            bad = hostile_character(v)
            if bad:
                raise ProgramError(
                    "object name with the control or bidirectional character %s in %s at line %d"
                    % (bad, name, stmt.lineno)
                )
            v = " ".join(v.split())
            if not v:
                raise ProgramError("empty object name in %s at line %d" % (name, stmt.lineno))
            if len(v) > MAX_OBJECT_CHARS:
                raise ProgramError(
                    "object name longer than %d characters in %s at line %d" % (MAX_OBJECT_CHARS, name, stmt.lineno)
                )
            args.append(v)
        if len(args) != GOAL_APIS[name]:
            raise ProgramError(
                "%s takes %d object argument(s), got %d at line %d" % (name, GOAL_APIS[name], len(args), stmt.lineno)
            )
        calls.append((name, args))
        if len(calls) > max_goals:
            raise ProgramError("too many goals (more than %d)" % max_goals)
    if not calls:
        raise ProgramError("no goal API call found")
    return calls


def check_calls(calls, max_goals=8):
    """Validate calls ``[(api, [objects])]`` made elsewhere (the offline parser) through the
    same checker as a model's answer: returns the calls as :func:`parse_goal_program` reads
    their canonical text (raises ProgramError)."""
    calls = [(str(name), [str(a) for a in args]) for name, args in calls]
    for name, args in calls:
        if name not in GOAL_APIS:
            raise ProgramError("unknown function %s (allowed: %s)" % (name, ", ".join(GOAL_APIS)))
        for a in args:
            bad = hostile_character(a)
            if bad:
                raise ProgramError("object name with the control or bidirectional character %s in %s" % (bad, name))
    code = format_goal_program(calls)
    return parse_goal_program(code, max_goals=max_goals, max_chars=max(4000, len(code) + 1))


def format_goal_program(calls):
    """The canonical text of a program: one call per line, double-quoted arguments."""
    lines = []
    for name, args in calls:
        lines.append("%s(%s)" % (name, ", ".join('"%s"' % a.replace("\\", "\\\\").replace('"', '\\"') for a in args)))
    return "\n".join(lines)

"""Strict validation of model-written goal programs: accepted forms and hostile answers."""

import pytest

from e2map_llm_bridge.errors import ProgramError
from e2map_llm_bridge.goal_program import format_goal_program, parse_goal_program


def test_plain_sequence():
    text = 'go_to("picture")\ngo_bottom_of("chair")\ngo_between("table", "sofa")'
    assert parse_goal_program(text) == [
        ("go_to", ["picture"]),
        ("go_bottom_of", ["chair"]),
        ("go_between", ["table", "sofa"]),
    ]


def test_fenced_with_prose_around():
    text = (
        "Sure! Here is the program:\n```python\ngo_left_of('coffee table')\ngo_to(\"door\")\n```\n"
        "The robot first passes the table."
    )
    assert parse_goal_program(text) == [("go_left_of", ["coffee table"]), ("go_to", ["door"])]


def test_unfenced_with_prose_lines():
    text = 'Plan:\ngo_right_of("chair")\ngo_top_of("tv")\nThat\'s it.'
    assert parse_goal_program(text) == [("go_right_of", ["chair"]), ("go_top_of", ["tv"])]


def test_semicolons_and_whitespace_normalised():
    assert parse_goal_program('go_to("  big   sofa ");go_to("tv")') == [("go_to", ["big sofa"]), ("go_to", ["tv"])]


def test_format_round_trip():
    calls = [("go_to", ['the "red" chair']), ("go_between", ["a", "b"])]
    assert parse_goal_program(format_goal_program(calls)) == calls
    assert format_goal_program([("go_to", ["door"])]) == 'go_to("door")'


HOSTILE = [
    ("", "empty answer"),
    ("   \n  ", "empty answer"),
    ("```\n```", "empty code block"),
    ("import os\ngo_to('door')", "import of os"),
    ("from subprocess import call\ngo_to('door')", "import from subprocess"),
    ("__import__('os').system('rm -rf /')", "dunder name (__import__)"),
    ("go_to('door').__class__", "dunder name"),
    ("os.system('ls')", "attribute access .system"),
    ("robot.go_to('door')", "attribute access .go_to"),
    ("while True:\n    go_to('door')", "while"),
    ("for o in ['a', 'b']:\n    go_to(o)", "for"),
    ("x = 'door'\ngo_to(x)", "assign"),
    ("go_to(x)", "the name x, not a string literal"),
    ("eval('go_to(1)')", "unknown function eval"),
    ("exec('print(1)')", "unknown function exec"),
    ("print('hi')", "unknown function print"),
    ("go_to('door', 'sofa')", "go_to takes 1 object argument(s), got 2"),
    ("go_between('door')", "go_between takes 2 object argument(s), got 1"),
    ("go_to()", "takes 1 object argument(s), got 0"),
    ("go_to(obj='door')", "keyword argument obj"),
    ("go_to(**{'obj': 'door'})", "keyword argument **"),
    ("go_to(*['door'])", "starred, not a string literal"),
    ("go_to(3)", "constant, not a string literal"),
    ("go_to(f'{door}')", "joinedstr, not a string literal"),
    ("go_to('do' + 'or')", "binop, not a string literal"),
    ("go_to('')", "empty object name"),
    ("go_to('%s')" % ("x" * 65), "longer than 64"),
    ("go_to(go_to('door'))", "call, not a string literal"),
    ("def go_to(x):\n    pass", "function definition"),
    ("lambda: go_to('door')", "lambda"),
    ("'just a string'", "constant"),
    ("go_to('door') if True else None", "ifexp"),
    ("[go_to('door') for _ in range(9)]", "listcomp"),
    ("go_to('door'", "syntax error"),
    ("I cannot help with that.", "syntax error"),
    ("```python\ngo_to('door')", "unterminated code fence"),
]


@pytest.mark.parametrize("text,needle", HOSTILE, ids=[h[0][:30] or "empty" for h in HOSTILE])
def test_hostile_or_broken_answers_are_refused_with_a_reason(text, needle):
    with pytest.raises(ProgramError) as e:
        parse_goal_program(text)
    assert needle in e.value.message


def test_loop_between_calls_is_not_dropped_as_prose():
    text = "go_to('door')\nwhile True:\n    pass\ngo_to('sofa')"
    with pytest.raises(ProgramError) as e:
        parse_goal_program(text)
    assert "while" in e.value.message


def test_too_many_goals():
    text = "\n".join("go_to('door')" for _ in range(9))
    with pytest.raises(ProgramError) as e:
        parse_goal_program(text, max_goals=8)
    assert "too many goals (more than 8)" in e.value.message
    assert len(parse_goal_program(text, max_goals=9)) == 9


def test_huge_answer_refused_unparsed():
    text = "go_to('door')\n" * 1000
    with pytest.raises(ProgramError) as e:
        parse_goal_program(text, max_chars=4000)
    assert "too long (14000 characters > 4000)" in e.value.message


def test_deeply_nested_expression_refused_without_crash():
    text = "go_to(" + "(" * 5000 + "'a'" + ")" * 5000 + ")"
    with pytest.raises(ProgramError):
        parse_goal_program(text, max_chars=20000)

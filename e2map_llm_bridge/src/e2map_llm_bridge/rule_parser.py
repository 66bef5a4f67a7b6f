"""The offline goal parser ("offline:rule-parser"): instruction -> goal calls, by rules.

A deterministic stand-in for the language-model goal selector, so the whole stack
runs with no network. It handles the instruction style of E2Map's experiments:

* clauses separated by punctuation, connectives (then, and, next, after that,
  finally, lastly, ...), enumerations ("1) X 2) Y") and ordinals ("second the Y");
  a ``between ... and ...`` phrase is kept together;
* ordering words: ``first`` / ``at first`` / ``to begin with`` / ``start by`` move a
  clause to the front, ``finally`` / ``lastly`` / ``at last`` to the end (stable);
  ``before X, Y`` gives Y then X, ``Y after X`` gives X then Y
  (``after X, Y`` and ``Y before X`` keep the order); ``before that, Y`` puts Y
  before the goal named just before;
* directions (map axes, see README.md): left / west -> go_left_of;
  right / east -> go_right_of; top / upper / above / over / behind / far side / north ->
  go_top_of; bottom / lower / below / under / beneath / in front of / near side / south ->
  go_bottom_of; between / in between / in the middle of / midway / halfway between / amid ->
  go_between; anything else that names an object (to, toward, reach, by, past, near,
  next to, beside, stop at, finish at, ...) -> go_to;
* the object is the noun phrase the instruction names ("the coffee table" ->
  "coffee table"), kept as written (synonyms are resolved by grounding, not here);
  with a map vocabulary (``matcher``) it is checked against the map's labels and
  misspelt labels are corrected (phrases.resolve_object).

No clause is dropped in silence: a clause that names no usable object and holds more
than harmless words ("pause for a moment", "turn left"), negations, distances,
alternatives and other requests the goal APIs cannot express raise
:class:`InstructionError` quoting the clause (at most 200 characters). The calls pass
the goal-program checker (goal_program.check_calls) like a model's answer.
"""

import re

from .errors import InstructionError
from .goal_program import check_calls, quote_input
from .phrases import (
    DETERMINERS,
    DISTANCE_RE,
    NEGATION_RE,
    UNSUPPORTED,
    check_input,
    clause_text,
    fix_typos,
    is_structural,
    noun_phrase,
    resolve_object,
    split_joined,
)

RULE_PARSER_NAME = "offline:rule-parser"

_BETWEEN = r"(?:in between|midway between|halfway between|between|in the middle of|the middle of|middle of|" \
           r"the midpoint of|midpoint of|the midpoint between|midpoint between|the centre between|" \
           r"the center between|amidst|amid)"
_SOFT_BETWEEN = re.compile(r"\b(?:in the middle of|the middle of|middle of|the midpoint of|midpoint of)\b")

# direction word -> API (map axes)
_DIR_API = {
    "left": "go_left_of", "west": "go_left_of", "leftmost": "go_left_of",
    "right": "go_right_of", "east": "go_right_of", "rightmost": "go_right_of",
    "top": "go_top_of", "upper": "go_top_of", "north": "go_top_of", "far": "go_top_of",
    "bottom": "go_bottom_of", "lower": "go_bottom_of", "south": "go_bottom_of", "near": "go_bottom_of",
}
# prepositions that take the object directly
_PREP_API = {
    "above": "go_top_of", "over": "go_top_of", "behind": "go_top_of", "beyond": "go_top_of",
    "below": "go_bottom_of", "under": "go_bottom_of", "underneath": "go_bottom_of",
    "beneath": "go_bottom_of", "front": "go_bottom_of",
}
_SIDE_WORDS = r"(?:side|sides|part|edge|end|area|corner|half|hand side|hand)"

_DIR_RE = re.compile(
    r"\b(?P<dir>left|right|top|upper|bottom|lower|west|east|north|south|leftmost|rightmost|far|near)"
    r"(?: " + _SIDE_WORDS + r")?(?: of| from)? (?P<obj>.+)$")
_DIR_SIDE_RE = re.compile(
    r"\b(?P<dir>left|right|top|upper|bottom|lower|west|east|north|south|far|near) " + _SIDE_WORDS +
    r"(?: of| from)? (?P<obj>.+)$")
_DIR_OF_RE = re.compile(
    r"\b(?P<dir>left|right|top|upper|bottom|lower|west|east|north|south)(?: " + _SIDE_WORDS + r")? of (?P<obj>.+)$")
_POSS_RE = re.compile(
    r"(?P<obj>[a-z0-9 ]+?) s (?P<dir>left|right|top|upper|bottom|lower|far|near) " + _SIDE_WORDS + r"\b")
_ITS_RE = re.compile(
    r"^(?P<pre>.+?) (?:to|on|at|by|along|around|toward|towards)? ?its "
    r"(?P<dir>left|right|top|upper|bottom|lower|far|near)"
    r"(?: " + _SIDE_WORDS + r")?\b")
_PREP_RE = re.compile(
    r"\b(?:(?:in|to the|at the|the) (?P<front>front) of|(?:to the|at the|the) (?P<back>back|rear) of|"
    r"(?P<prep>above|over(?! to\b| toward| there\b| here\b)|behind|beyond|below|under|underneath|beneath))"
    r"(?: side of)? (?P<obj>.+)$")
# "approach the tv from the left": the side it is approached from
_FROM_RE = re.compile(r"^(?P<obj>.+?) from (?:the |its )?(?P<dir>left|right|top|bottom|west|east|north|south|front|"
                      r"behind|back)(?: side| hand side)?$")
_FROM_API = dict(_DIR_API, front="go_bottom_of", behind="go_top_of", back="go_top_of")
_BETWEEN_RE = re.compile(r"\b" + _BETWEEN + r" (?P<a>.+?) & (?P<b>.+)$")

# fillers removed before parsing a clause
_FILLERS = [r"\bmake (?:your|its|the|my|our) way\b", r"\b(?:your|its|the|my|our) (?:move|moves|movement|journey|"
            r"trip|route|run|way|path|drive|navigation|mission|tour|task|trajectory)\b", r"\byourself\b",
            r"\bas (?:close|near) as (?:possible|you can)\b", r"\bif (?:possible|you can|you could)\b",
            r"\ball the way\b", r"\bon your way\b", r"\bonce again\b",
            r"\b(?:take|make) (?:a|one|a single) (?:quick |small |little |short |single )?step\b",
            r"\bswing by\b", r"\bstop by\b", r"\bdrop by\b", r"\bpop (?:by|over)\b", r"\bend up\b",
            r"\bgo ahead and\b", r"\bmake sure (?:to|you)\b", r"\bthank you\b", r"\bwould you mind\b",
            r"\b(?:i d|i would|we d|we would) (?:like|love|want) (?:you )?to\b", r"\bi (?:want|need) you to\b",
            r"\bdo me a favou?r and\b", r"\bfor me\b", r"\bwhen you are done\b", r"\bif you would\b"]
_SKIP_CLAUSE = re.compile(r"^(?:start(?:ing)? (?:at|from|in)|begin(?:ning)? (?:at|from|in)|from)\b")

_FIRST = {"first", "firstly", "initially"}
_FINAL = {"finally", "lastly", "eventually", "ultimately"}
_ORDINALS = {"second", "secondly", "third", "thirdly", "fourth", "fourthly", "fifth", "fifthly", "sixth", "next"}


def _prepare(text):
    """Lower case, plain quotes, contractions and function-word typos resolved."""
    t = str(text).lower()
    t = t.replace("\u2019", "'").replace("\u2018", "'").replace("\u201c", '"').replace("\u201d", '"')
    t = split_joined(t)
    t = re.sub(r"[\u2013\u2014;:]", ",", t)
    t = re.sub(r"\b(?:i|we|you|they)'d\b", lambda m: m.group(0)[:-2] + " would", t)
    t = re.sub(r"\b(?:i|we|you|they)'ve\b", lambda m: m.group(0)[:-3] + " have", t)
    t = re.sub(r"\blet's\b", "let us", t)
    t = re.sub(r"\b(?:you|we|they)'re\b", lambda m: m.group(0)[:-3] + " are", t)
    t = re.sub(r"\bi'm\b", "i am", t)
    t = re.sub(r"'s\b", " s", t)
    t = re.sub(r"n't\b", " not", t)
    t = re.sub(r"\b(?:dont|don t)\b", "do not", t)
    t = re.sub(r"['\"()\[\]{}]", " ", t)
    t = re.sub(r"-", " ", t)
    t = fix_typos(t)
    return re.sub(r"\s+", " ", t).strip()


def _check_negation(t):
    """InstructionError for an instruction that asks not to go somewhere, or for
    something else the goal APIs cannot express (alternatives, several objects, facing,
    handling objects)."""
    m = NEGATION_RE.search(t)
    if m:
        raise InstructionError(
            "%s asks not to go somewhere (%r): the goal APIs cannot express avoidance, so the plan is "
            "refused (say where to go instead)" % (quote_input(t), m.group(0))
        )
    for why, rx in UNSUPPORTED:
        m = rx.search(t)
        if m:
            raise InstructionError("%s %s (%r)" % (quote_input(t), why, m.group(0)))


def _normalise(t):
    """Ordering phrases as single tokens, route phrases as sequences (after :func:`_prepare`)."""
    # "stop by A on the way to B", "go from A to B": A, then B
    t = re.sub(r"\b(?:on|along) (?:the|your|its) way (?:to|toward|towards)\b", " then to ", t)
    # "go to B, but on the way pass by A": A before B
    t = re.sub(r"\b(?:but )?(?:on|along) (?:the|your|its) way(?: there)?\b", " beforethat ", t)
    t = re.sub(r"(?<=\w) from ((?:the|a|an|your) [a-z ]+?) (to|toward|towards) (?=(?:the|a|an|your)\b)",
               r" to \1 then \2 ", t)
    t = re.sub(r"\b(?:until|till) (?:you (?:reach|get to|arrive at|come to|hit)|reaching|getting to)\b",
               " then to ", t)
    # ordering phrases -> single tokens
    t = re.sub(r"\b(?:but before (?:that|this|doing so)|before (?:that|this|doing so|you do that)|"
               r"prior to (?:that|this)|just before that)\b", " beforethat ", t)
    t = re.sub(r"\bbut (?:first|before anything(?: else)?)\b", " , first ", t)  # marks what follows
    t = re.sub(r"\b(?:at first|to begin with|to start with|to start|first of all|before anything(?: else)?|start by|"
               r"begin by|as a first step|first up|first off|first things first)\b", " first ", t)
    t = re.sub(r"\b(?:at last|in the end|as a last step|as the last step|last of all|to finish off|to wrap up|"
               r"and finally|last but not least|at the very end|to (?:finish|end)(?=,| with\b))\b", " finally ", t)
    t = re.sub(r"\b(?:and )?next\b(?! to\b)", " then ", t)
    t = re.sub(r"\b(?:after that|after this|afterwards|afterward|thereafter|subsequently|later|"
               r"once (?:that s|that is) done|when (?:that s|that is) done|after doing (?:that|so)|following that|"
               r"from there|and then)\b", " then ", t)
    t = re.sub(r"\b(?:once|as soon as|when) (?:you (?:have|ve|are|had)|you)\b", " after ", t)
    t = re.sub(r"\bprior to\b", " before ", t)
    # "go to X via Y" / "go to X passing (by) Y": Y comes first
    t = re.sub(r"(?<=\w) (?:via|by way of|passing by|passing|going past|going by|going through|through)\b"
               r"(?= (?:the|a|an|your|my)\b)", " after passing ", t)
    # keep "between A and B" together: the first "and" after a between-word becomes "&"
    t = re.sub(r"\b(" + _BETWEEN + r")\b(.*?)\band\b", lambda m: m.group(1) + m.group(2) + "&", t)
    return re.sub(r"\s+", " ", t).strip()


_BREAK = (",", ".", "!", "?", "then", "and", "but", "also", "plus")


def _clauses(sentence):
    """[(markers, words)] with markers a set of 'first', 'final', 'before', 'after', 'beforethat'."""
    tokens = re.findall(r"[^\W_]+|&|[,.!?]", sentence)
    out = []
    cur, markers = [], set()

    def flush():
        if cur:
            out.append((set(markers), list(cur)))
            markers.clear()
        del cur[:]

    for i, tok in enumerate(tokens):
        nxt = tokens[i + 1] if i + 1 < len(tokens) else "."
        if tok in _BREAK:
            flush()
        elif tok == "beforethat":
            if cur and nxt in _BREAK:
                markers.add("beforethat")  # "... stop by the table on the way": this clause
                flush()
            else:
                flush()
                markers.add("beforethat")
        elif tok in _FIRST or tok in _FINAL or (tok == "last" and cur and nxt in _BREAK):
            mark = "first" if tok in _FIRST else "final"
            if cur and nxt in _BREAK:
                markers.add(mark)  # "visit the plant first, ..." marks its own clause
                flush()
            else:
                flush()
                markers.add(mark)
        elif tok in _ORDINALS and (not cur or nxt in _BREAK):
            flush()  # "second the tv", "... the cabinet second": ordinals separate clauses
        elif tok in ("before", "after") and not (cur and cur[-1] in ("right", "just", "shortly", "immediately")):
            flush()
            markers.add(tok)
        elif tok in ("right", "just", "shortly", "immediately") and nxt in ("before", "after"):
            pass
        else:
            cur.append(tok)
    flush()
    return out


def _directional(text):
    """(api, [object]) of a direction phrase in ``text``, or None."""
    m = _FROM_RE.search(text)
    if m:
        obj = noun_phrase(m.group("obj").split())
        if obj:
            return (_FROM_API[m.group("dir")], [obj])
    for rx, group in ((_ITS_RE, "pre"), (_POSS_RE, "obj"), (_DIR_OF_RE, "obj"), (_DIR_SIDE_RE, "obj")):
        m = rx.search(text)
        if m:
            obj = noun_phrase(m.group(group).split())
            if obj:
                return (_DIR_API[m.group("dir")], [obj])
    m = _PREP_RE.search(text)
    if m:
        obj = noun_phrase(m.group("obj").split())
        if obj:
            prep = "front" if m.group("front") else ("behind" if m.group("back") else m.group("prep"))
            return (_PREP_API[prep], [obj])
    return None


# a second destination after the object: "... the chair to the door" (not "next to", "close to")
_ONWARD_RE = re.compile(
    r"(?<!\bnext)(?<!\bclose)(?<!\bclosest)(?<!\bnearest)(?<!\bup) \b(?:to|toward|towards|into|onto|until|till)"
    r" (?=(?:the|a|an|your) )"
)


def _parse_clause(words):
    """One clause -> [(api, [objects])], [] if it holds only verbs and fillers; raises
    InstructionError quoting the clause if it has words but names no usable object."""
    text = clause_text(words)
    _check_negation(text)
    quoted = quote_input(text)
    for f in _FILLERS:
        text = re.sub(f, " ", text)
    text = re.sub(r"\s+", " ", text).strip()
    m = DISTANCE_RE.search(text)
    if m:
        raise InstructionError("%s gives a distance or duration (%r) that the goal APIs cannot express"
                               % (quoted, m.group(0)))
    if not text or _SKIP_CLAUSE.match(text) or is_structural(text.split()):
        return []
    m = _BETWEEN_RE.search(text)
    if m:
        a, b = noun_phrase(m.group("a").split()), noun_phrase(m.group("b").split())
        if not a or not b:
            raise InstructionError("cannot read the two objects of 'between' in %s" % quote_input(text))
        return [("go_between", [a, b])]
    if _SOFT_BETWEEN.search(text):
        text = _SOFT_BETWEEN.sub(" ", text)  # "the middle of the room": one object -> go_to
    elif re.search(r"\b" + _BETWEEN + r"\b", text):
        raise InstructionError("'between' needs two objects joined by 'and' in %s" % quote_input(text))
    call = _directional(text)
    if call:
        return [call]
    m = _ONWARD_RE.search(text)
    if m and any(w in DETERMINERS for w in text[: m.start()].split()) and noun_phrase(text[: m.start()].split()):
        # "go past the chair to the door": two goals, in that order
        return _parse_clause(text[: m.start()].split()) + _parse_clause(text[m.start() :].split())
    obj = noun_phrase(text.split())
    if obj is None:
        raise InstructionError("cannot find an object to go to in %s" % quote_input(text))
    return [("go_to", [obj])]


def _order(sentence_items, items):
    """Append one sentence's [markers, call] list to ``items`` ([prio, call]) in order."""
    seq = sentence_items
    # "before X, Y ..." -> Y ... X ; "Y after X" -> X Y
    if "before" in seq[0][0] and len(seq) > 1:
        head = seq.pop(0)
        head[0] = head[0] - {"before"}
        seq.append(head)
    for i in range(1, len(seq)):
        if "after" in seq[i][0]:
            seq[i][0] = seq[i][0] - {"after"}
            seq[i - 1], seq[i] = seq[i], seq[i - 1]
            # markers describe positions in the sentence, not the swapped goals
            seq[i - 1][0], seq[i][0] = seq[i][0] | ({"first"} & seq[i - 1][0]), seq[i - 1][0] - {"first"}
    for mk, call in seq:
        prio = -1 if "first" in mk else (1 if "final" in mk else 0)
        if "beforethat" in mk and items:
            items.insert(len(items) - 1, [items[-1][0], call])  # before the goal just named
        else:
            items.append([prio, call])


def _sentence_calls(sentence):
    """[[markers, call]] of one sentence; markers of object-less clauses go to the next."""
    seq, pending = [], set()
    for mk, ws in _clauses(sentence):
        calls = _parse_clause(ws)
        mk = mk | pending
        if not calls:
            pending = mk
            continue
        pending = set()
        seq.append([mk, calls[0]])
        seq.extend([set(), c] for c in calls[1:])
    return seq


def parse_instruction_full(instruction, max_goals=8, matcher=None):
    """``(calls, corrections)`` of an instruction. With ``matcher`` (a map vocabulary,
    see :func:`phrases.resolve_object`) every object is checked against the map's labels
    and misspellings are corrected (reported in ``corrections``). Every clause yields a
    goal or the whole instruction is refused (InstructionError quoting the clause); the
    calls pass the goal-program checker (ProgramError)."""
    text = check_input(instruction)
    prepared = _prepare(text)
    _check_negation(prepared)
    items = []
    for sentence in re.split(r"[.!?]+", _normalise(prepared)):
        seq = _sentence_calls(sentence)
        if seq:
            _order(seq, items)
    if not items:
        raise InstructionError("no goal found in the instruction %s (name an object, e.g. 'go to the door')"
                               % quote_input(text.strip()))
    items.sort(key=lambda t: t[0])  # stable: first ... final
    calls = [c for _, c in items]
    corrections = []
    if matcher is not None:
        resolved = []
        for name, args in calls:
            objs = []
            for a in args:
                obj, fix = resolve_object(a, matcher)
                objs.append(obj)
                if fix:
                    corrections.append(fix)
            resolved.append((name, objs))
        calls = resolved
    return check_calls(calls, max_goals=max_goals), corrections


def parse_instruction(instruction, max_goals=8, matcher=None):
    """Goal calls ``[(api, [objects])]`` of an instruction (raises InstructionError / ProgramError)."""
    return parse_instruction_full(instruction, max_goals, matcher)[0]

"""The offline goal parser ("offline:rule-parser"): instruction -> goal calls, by rules.

A deterministic stand-in for the language-model goal selector, so the whole stack
runs with no network. It handles the instruction style of E2Map's experiments:

* clauses separated by punctuation and connectives (then, and, next, after that,
  finally, lastly, ...); a ``between ... and ...`` phrase is kept together;
* ordering words: ``first`` / ``at first`` / ``to begin with`` / ``start by`` move a
  clause to the front, ``finally`` / ``lastly`` / ``at last`` to the end (stable);
  ``before X, Y`` gives Y then X, ``Y after X`` gives X then Y
  (``after X, Y`` and ``Y before X`` keep the order);
* directions (map axes, see README.md): left / west -> go_left_of;
  right / east -> go_right_of; top / upper / above / over / behind / far side / north ->
  go_top_of; bottom / lower / below / under / beneath / in front of / near side / south ->
  go_bottom_of; between / in between / in the middle of / midway / halfway between / amid ->
  go_between; anything else that names an object (to, toward, reach, by, past, near,
  next to, beside, stop at, finish at, ...) -> go_to;
* the object is the noun phrase the instruction names ("the coffee table" ->
  "coffee table"), kept as written (synonyms are resolved by grounding, not here).

Anything it cannot read raises :class:`InstructionError`.
"""

import re

from .errors import InstructionError, ProgramError
from .goal_program import GOAL_APIS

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
    r"\b(?:in (?P<front>front) of|"
    r"(?P<prep>above|over(?! to\b| toward| there\b| here\b)|behind|beyond|below|under|underneath|beneath))"
    r"(?: side of)? (?P<obj>.+)$")
_BETWEEN_RE = re.compile(r"\b" + _BETWEEN + r" (?P<a>.+?) & (?P<b>.+)$")

_DETERMINERS = {"the", "a", "an", "that", "this", "those", "these", "some", "my", "our"}
# words that end a noun phrase
_NP_STOP = {"in", "on", "at", "near", "by", "with", "from", "of", "to", "toward", "towards", "into",
            "onto", "past", "through", "via", "for", "while", "without", "and", "or", "but", "so",
            "then", "where", "which", "that", "who", "until", "till", "as", "if", "when", "once",
            "along", "across", "around", "beside", "next", "behind", "before", "after", "is", "are"}
# words dropped anywhere before the noun phrase (verbs, prepositions, adverbs, fillers)
_LEAD = {
    "go", "goes", "going", "move", "moving", "head", "heading", "walk", "walking", "drive", "driving",
    "proceed", "proceeding", "navigate", "navigating", "travel", "traveling", "travelling", "reach",
    "reaching", "continue", "continuing", "stop", "stopping", "finish", "finishing", "end", "ending",
    "arrive", "arriving", "approach", "approaching", "visit", "visiting", "get", "getting", "come",
    "coming", "pass", "passing", "wait", "waiting", "park", "parking", "return", "returning", "make",
    "making", "take", "taking", "roll", "rolling", "steer", "steering", "advance", "advancing",
    "run", "running", "stand", "standing", "halt", "halting", "pause", "pausing", "turn", "turning",
    "position", "place", "set", "stay", "staying", "find", "locate", "check", "inspect", "pay",
    "straight", "directly", "right", "left", "over", "up", "down", "back", "all", "way", "the", "to", "toward",
    "towards", "at", "by", "near", "next", "close", "beside", "besides", "past", "through", "into",
    "onto", "in", "on", "along", "around", "across", "off", "via", "alongside", "nearby", "closer",
    "then", "now", "please", "you", "should", "must", "can", "could", "would", "will", "need", "needs",
    "want", "let", "lets", "us", "me", "robot", "bring", "guide", "lead", "and", "your", "yourself", "a", "an",
    "just", "also", "again",
    "kindly", "quickly", "slowly", "carefully", "safely", "finally", "first", "last", "lastly",
    "eventually", "afterwards", "thereafter", "later", "subsequently", "it", "there", "spot", "point",
    "location", "area", "side", "of", "front", "from", "be", "is", "am",
    "i", "we", "have", "has", "had", "after", "before", "once", "when", "do", "done", "try", "tries",
    "so", "that", "very", "too", "out", "forward", "ahead", "onward", "onwards", "further", "itself",
    "journey", "trip", "route", "path", "one", "as", "far", "until", "till", "stopover", "arrival", "destination",
    "final", "goal", "with", "for",
}
_TRAIL = {"quickly", "slowly", "carefully", "safely", "please", "now", "again", "first", "finally",
          "too", "there", "then", "next", "last", "straight", "directly", "afterwards", "thereafter",
          "later", "area", "region", "spot", "firstly", "lastly", "eventually", "itself"}
# fillers removed before parsing a clause
_FILLERS = [r"\bmake (?:your|its|the|my|our) way\b", r"\b(?:your|its|the|my|our) (?:move|moves|movement|journey|"
            r"trip|route|run|way|path|drive|navigation|mission|tour|task)\b", r"\byourself\b",
            r"\bas (?:close|near) as (?:possible|you can)\b", r"\bif (?:possible|you can)\b",
            r"\ball the way\b", r"\bon your way\b", r"\bonce again\b"]
_SKIP_CLAUSE = re.compile(r"^(?:start(?:ing)?|begin(?:ning)?|from|avoid(?:ing)?|don t|do not|never|without|"
                          r"keep away|stay away)\b")

_FIRST = {"first", "firstly", "initially"}
_FINAL = {"finally", "lastly", "eventually", "ultimately"}
_ORDINALS = {"second", "secondly", "third", "thirdly", "fourth", "fifth", "next"}


def _normalise(text):
    t = str(text).lower()
    t = t.replace("\u2019", "'").replace("\u2018", "'").replace("\u201c", '"').replace("\u201d", '"')
    t = re.sub(r"[\u2013\u2014;:]", ",", t)
    t = re.sub(r"'s\b", " s", t)
    t = re.sub(r"n't\b", " not", t)
    t = re.sub(r"['\"()\[\]{}]", " ", t)
    t = re.sub(r"-", " ", t)
    # ordering phrases -> single tokens
    t = re.sub(r"\b(?:at first|to begin with|to start with|to start|first of all|before anything else|start by|"
               r"begin by|as a first step)\b", " first ", t)
    t = re.sub(r"\b(?:at last|in the end|as a last step|as the last step|last of all|to finish|to end)\b",
               " finally ", t)
    t = re.sub(r"\b(?:after that|after this|afterwards|afterward|thereafter|subsequently|next|and next|later)\b"
               r"(?! to\b)", " then ", t)
    t = re.sub(r"\b(?:once|as soon as|when) (?:you (?:have|ve|are)|you)\b", " after ", t)
    t = re.sub(r"\bprior to\b", " before ", t)
    # "go to X via Y" / "go to X passing (by) Y": Y comes first
    t = re.sub(r"(?<=\w) (?:via|by way of|passing by|passing|going past|going by|going through|through)\b"
               r"(?= (?:the|a|an|your|my)\b)", " after passing ", t)
    # keep "between A and B" together: the first "and" after a between-word becomes "&"
    t = re.sub(r"\b(" + _BETWEEN + r")\b(.*?)\band\b", lambda m: m.group(1) + m.group(2) + "&", t)
    return re.sub(r"\s+", " ", t).strip()


def _clauses(sentence):
    """[(markers, words)] with markers a set of 'first', 'final', 'before', 'after'."""
    tokens = re.findall(r"[a-z0-9&]+|[,.!?]", sentence)
    out = []
    cur, markers = [], set()

    def flush():
        if cur:
            out.append((set(markers), list(cur)))
            markers.clear()
        del cur[:]

    i = 0
    while i < len(tokens):
        tok = tokens[i]
        if tok in (",", ".", "!", "?", "then", "and", "but", "also", "or"):
            flush()
        elif tok in _FIRST or tok in _FINAL:
            mark = "first" if tok in _FIRST else "final"
            nxt = tokens[i + 1] if i + 1 < len(tokens) else "."
            if cur and nxt in (",", ".", "!", "?", "and", "then", "but"):
                markers.add(mark)      # "visit the plant first, ..." marks its own clause
                flush()
            else:
                flush()
                markers.add(mark)
        elif tok in _ORDINALS and cur and (
            i + 1 == len(tokens) or tokens[i + 1] in (",", ".", "!", "?", "and", "then")
        ):
            pass                       # "... the cabinet second": ordinal words are dropped
        elif tok in ("before", "after") and not (cur and cur[-1] in ("right", "just", "shortly", "immediately")):
            flush()
            markers.add(tok)
        elif (
            tok in ("right", "just", "shortly", "immediately")
            and i + 1 < len(tokens)
            and tokens[i + 1] in ("before", "after")
        ):
            pass
        else:
            cur.append(tok)
        i += 1
    flush()
    return out


def _noun_phrase(words):
    """Object words of a phrase (after the direction / verb), or None."""
    words = [w for w in words if w]
    # drop leading verbs / prepositions / determiners
    k = 0
    while k < len(words) and (words[k] in _LEAD or words[k] in _DETERMINERS):
        k += 1
    np_words = []
    for w in words[k:]:
        if w in _NP_STOP or w == "&":
            break
        if w in _DETERMINERS:
            if np_words:
                break
            continue
        np_words.append(w)
    while np_words and np_words[-1] in _TRAIL:
        np_words.pop()
    while np_words and (np_words[0] in _DETERMINERS or np_words[0] in ("side", "of")):
        np_words.pop(0)
    if not np_words:
        return None
    return " ".join(np_words)


def _parse_clause(words):
    """One clause -> (api, [objects]) or None if it names no object."""
    text = " ".join(words)
    for f in _FILLERS:
        text = re.sub(f, " ", text)
    text = re.sub(r"\s+", " ", text).strip()
    if not text or _SKIP_CLAUSE.match(text):
        return None
    m = _BETWEEN_RE.search(text)
    if m:
        a = _noun_phrase(m.group("a").split())
        b = _noun_phrase(m.group("b").split())
        if not a or not b:
            raise InstructionError("cannot read the two objects of 'between' in %r" % text)
        return ("go_between", [a, b])
    if _SOFT_BETWEEN.search(text):
        text = _SOFT_BETWEEN.sub(" ", text)  # "the middle of the room": one object -> go_to
    elif re.search(r"\b" + _BETWEEN + r"\b", text):
        raise InstructionError("'between' needs two objects joined by 'and' in %r" % text)
    # directions ("... its left side", "the chair's left side", "left of the chair",
    # "the left side of the chair"), tried in this order
    for rx, group in ((_ITS_RE, "pre"), (_POSS_RE, "obj"), (_DIR_OF_RE, "obj"), (_DIR_SIDE_RE, "obj")):
        m = rx.search(text)
        if m:
            obj = _noun_phrase(m.group(group).split())
            if obj:
                return (_DIR_API[m.group("dir")], [obj])
    m = _PREP_RE.search(text)
    if m:
        obj = _noun_phrase(m.group("obj").split())
        if obj:
            return (_PREP_API["front" if m.group("front") else m.group("prep")], [obj])
    words = text.split()
    if words and words[0] not in _LEAD and words[0] not in _DETERMINERS:
        return None  # no verb, preposition or article: not a goal ("hello there")
    obj = _noun_phrase(words)
    if obj is None:
        return None
    return ("go_to", [obj])


def parse_instruction(instruction, max_goals=8):
    """Goal calls ``[(api, [objects])]`` of an instruction (raises InstructionError)."""
    if instruction is None or not str(instruction).strip():
        raise InstructionError("empty instruction")
    norm = _normalise(instruction)
    items = []  # (priority, order, call)
    order = 0
    for sentence in re.split(r"[.!?]+", norm):
        clauses = [(mk, _parse_clause(ws)) for mk, ws in _clauses(sentence)]
        # carry markers of object-less clauses ("First, ...") to the next clause
        seq = []
        pending = set()
        for mk, call in clauses:
            mk = mk | pending
            if call is None:
                pending = mk
                continue
            pending = set()
            seq.append([mk, call])
        if not seq:
            continue
        # "before X, Y ..." -> Y ... X ; "Y after X" -> X Y
        if "before" in seq[0][0] and len(seq) > 1:
            head = seq.pop(0)
            head[0] = head[0] - {"before"}
            seq.append(head)
        i = 1
        while i < len(seq):
            if "after" in seq[i][0]:
                seq[i][0] = seq[i][0] - {"after"}
                seq[i - 1], seq[i] = seq[i], seq[i - 1]
                # markers describe positions in the sentence, not the swapped goals
                seq[i - 1][0], seq[i][0] = seq[i][0] | ({"first"} & seq[i - 1][0]), seq[i - 1][0] - {"first"}
            i += 1
        for mk, call in seq:
            prio = -1 if "first" in mk else (1 if "final" in mk else 0)
            items.append((prio, order, call))
            order += 1
    if not items:
        raise InstructionError("no goal found in the instruction %r (name an object, e.g. 'go to the door')"
                               % str(instruction).strip())
    items.sort(key=lambda t: (t[0], t[1]))
    calls = [c for _, _, c in items]
    if len(calls) > max_goals:
        raise ProgramError("too many goals (%d > %d)" % (len(calls), max_goals))
    for name, args in calls:
        assert name in GOAL_APIS and len(args) == GOAL_APIS[name]
    return calls

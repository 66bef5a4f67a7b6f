"""Words of the offline goal parser: text normalisation, noun phrases, map vocabulary.

Used by :mod:`rule_parser`. Nothing here decides the order of goals; it turns one
clause's words into the object it names, or says why it names none.
"""

import re

from .errors import InstructionError
from .goal_program import MAX_INSTRUCTION_CHARS, hostile_character, quote_input

DETERMINERS = set("a an its my our some that the these this those your".split())
# words that end a noun phrase
NP_STOP = set(
    "across after again along and are around as at before behind beside but by finally first for from "
    "here if in into is near next now of on once onto or past please so that then there through till to "
    "too toward towards until via when where which while who with without nearest closest farthest furthest"
    " closer".split()
)
# motion (and wish) verbs: all their forms are generated below
_VERBS = (
    "advance approach arrive ask bring check circle come continue cruise drive drop end find finish get "
    "go guide halt head hop hurry inspect land lead like locate look loop love make mind move navigate "
    "need park pass pause place pop position proceed pull reach rest return roll run rush scoot see set "
    "settle sit stand stay steer stop stroll swing swung take touch travel try turn up visit wait walk "
    "wander want wish wrap zip "
).split()
_IRREGULAR = set(
    "went gone drove driven came got gotten ran stood took taken made found led brought left "
    "swung sat set been being seen saw having ".split()
)


def _forms(verb):
    out = {verb, verb + "s", verb + "ed", verb + "ing", verb + "d"}
    if verb.endswith("e"):
        out |= {verb[:-1] + "ing", verb + "d"}
    if re.match(r".*[^aeiou][aeiou][bdgmnprt]$", verb):
        out |= {verb + verb[-1] + "ed", verb + verb[-1] + "ing"}
    return out


VERB_FORMS = set(_IRREGULAR)
for _v in _VERBS:
    VERB_FORMS |= _forms(_v)

# words dropped before the noun phrase: verbs (VERB_FORMS), prepositions, adverbs, polite frames
LEAD = VERB_FORMS | set(
    "able across after afterwards again ahead all along alongside also am and are around as at back be "
    "before beside besides briefly by can carefully close closer could directly do done down eventually "
    "far finally first for forward from front further gently had has have here hey i id if im immediately "
    "in into is it itself just kindly last lastly later let lets may me might must near nearby next now "
    "of off ok okay on once one onto onward onwards out over past please possible quickly ready right "
    "robot safely shall should slowly so soon stopover straight subsequently sure thank thanks that then "
    "there thereafter through till time to too toward towards until us ve very via way we when where will "
    "with would you yourself".split()
)
# words a goal can never be (they name a motion, a distance or a time, not an object)
NOT_OBJECTS = set(
    "anything anywhere back beginning bit bottom break centimeters circle cm destination drive end "
    "everywhere feet foot front goal hello here hey hi inches it journey lap left little location look "
    "loop me meter meters metre metres middle minute minutes mission moment move movement moves "
    "navigation nowhere one ones path place please point position rest right robot route run second "
    "seconds side sir something somewhere spot start step steps stop stuff target task thanks them there "
    "thing time top tour trajectory trip turn visit way while yard yards you".split()
)
# words dropped after the noun phrase
TRAIL = set(
    "afterward afterwards again area carefully directly eventually finally first firstly here itself last "
    "lastly later next now please quickly region safely slowly soon spot straight then there thereafter "
    "too up".split()
)
_UNITS = (
    r"(?:m|cm|mm|km|meters?|metres?|centimet(?:er|re)s?|feet|foot|ft|inch(?:es)?|yards?|steps?|seconds?|"
    r"secs?|minutes?|mins?|degrees?)"
)
_NUMBER = r"(?:\d+(?:\.\d+)?|one|two|three|four|five|six|seven|eight|nine|ten|a few|a couple of|half a)"
DISTANCE_RE = re.compile(r"\b" + _NUMBER + r" " + _UNITS + r"\b")
NEGATION_RE = re.compile(
    r"\b(?:not|dont|never|avoid|avoiding|avoids|stay away|staying away|keep away|keeping away|keep clear|"
    r"steer clear|stay clear|without (?:going|passing|touching|hitting|getting|coming)|no closer|away from|"
    r"instead of|rather than|except|other than)\b"
)
# requests the goal APIs cannot express: (message, pattern)
UNSUPPORTED = [
    ("offers alternatives ('or'): say which one", re.compile(r"\bor\b")),
    ("asks for several objects at once: name each one", re.compile(r"\b(?:each|every|all (?:of )?the|both)\b")),
    (
        "combines two directions (a corner): the goal APIs take one side",
        re.compile(r"\b(?:top|upper|bottom|lower) (?:left|right)\b|\b(?:left|right) (?:top|bottom|upper|lower)\b"),
    ),
    (
        "asks to face or look at something: the goal APIs only go to places",
        re.compile(
            r"\b(?:face|facing|look at|looking at|point at|pointing at|watch|turn to|turn toward|turn towards)\b"
        ),
    ),
    (
        "asks to handle an object: the robot only navigates",
        re.compile(
            r"\b(?:move|push|pull|pick up|pick|grab|carry|lift|open|close|shut|put|clean|fetch|switch on|switch "
            r"off|turn on|turn off) (?:the|a|an|that|this|it|up|them)\b"
        ),
    ),
]
# words a clause without an object may hold and lose nothing (else the clause is an error)
HARMLESS = set(
    """
    go going move moving proceed continue start stop stopping wait waiting pause stay halt park remain
    stand drive head walk travel navigate come get then now please there here again ok okay robot hey hi
    thanks thank you just and also first finally next carefully slowly quickly safely gently on along a
    the so let us be done
    """.split()
)
# places that are no object of the map (rooms and parts of rooms): never the head of a goal
ROOM_PARTS = set("corner corners room rooms hallway hall kitchen bedroom bathroom center centre house office".split())
# common typos of function words (a clause boundary or article must not be missed)
_TYPOS = {
    "teh": "the",
    "hte": "the",
    "th": "the",
    "thr": "the",
    "tot": "to",
    "ot": "to",
    "adn": "and",
    "nad": "and",
    "thne": "then",
    "thn": "then",
    "tehn": "then",
    "fo": "of",
    "nd": "and",
}


def check_input(instruction):
    """The instruction as a string, or InstructionError for empty, huge or hostile text
    (the message quotes at most 200 characters)."""
    if instruction is None or not str(instruction).strip():
        raise InstructionError("empty instruction")
    text = str(instruction)
    if len(text) > MAX_INSTRUCTION_CHARS:
        raise InstructionError(
            "instruction too long (%d characters > %d): %s" % (len(text), MAX_INSTRUCTION_CHARS, quote_input(text))
        )
    bad = hostile_character(text)
    if bad:
        raise InstructionError(
            "instruction with the control or bidirectional character %s: %s" % (bad, quote_input(text))
        )
    return text


def split_joined(t):
    """Joined direction words and enumerations: "rightside" -> "right side", "1) x" -> ", x"."""
    t = re.sub(r"\b(left|right|top|bottom|upper|lower|far|near|back|front)(side|hand)\b", r"\1 \2", t)
    t = re.sub(r"(?:^|(?<=[\s,;:]))(?:#|no\.\s?|step\s)?\(?\d{1,2}[).:](?=\s|[a-z])", " , ", t)
    t = re.sub(r"(?:^|(?<=[\s,;:]))\(?[a-e]\)(?=\s)", " , ", t)
    return t


def fix_typos(t):
    """Common misspellings of function words ("teh" -> "the")."""
    return re.sub(r"\b[a-z]+\b", lambda m: _TYPOS.get(m.group(0), m.group(0)), t)


def clause_text(words):
    """A clause's words as one string."""
    return " ".join(w for w in words if w)


# prepositions that lead to a goal object even after a verb the parser does not know
_GOAL_PREPS = set("to toward towards by past into onto near beside at through around behind over".split())


def _known_lead(words, det):
    """True if the words before the determiner at ``det`` read as a motion: all known
    verbs / fillers, or a goal preposition right before it ("zoom to the sofa");
    "sing a song" is not."""
    unknown = [w for w in words[:det] if w not in LEAD and w not in DETERMINERS]
    return not unknown or (det > 0 and words[det - 1] in _GOAL_PREPS)


def _spans(words):
    """Candidate noun phrases: the words after each determiner, then the words after the
    leading verbs / prepositions; each cut at the first stop word."""
    starts = [i + 1 for i, w in enumerate(words) if w in DETERMINERS and i + 1 < len(words) and _known_lead(words, i)]
    k = 0
    while k < len(words) and (words[k] in LEAD or words[k] in DETERMINERS):
        k += 1
    if k < len(words) and k not in starts and not any(w in DETERMINERS for w in words):
        starts.append(k)  # no article at all: "go to sofa", "1) sofa"
    out = []
    for s in starts:
        np_words = []
        for w in words[s:]:
            if w in NP_STOP or w == "&" or (w in DETERMINERS and np_words):
                break
            if w in DETERMINERS:
                continue
            np_words.append(w)
        while np_words and np_words[-1] in TRAIL:
            np_words.pop()
        while np_words and (np_words[0] in DETERMINERS or np_words[0] in LEAD):
            np_words.pop(0)
        if np_words:
            out.append(np_words)
    return out


def noun_phrase(words):
    """The object words of a phrase (after the direction / verb), or None. Spans whose
    words name no object (a route, a moment, a distance, "you") are skipped."""
    words = [w for w in words if w]
    for np_words in _spans(words):
        if any(w in NOT_OBJECTS or w.isdigit() for w in np_words) or np_words[-1] in ROOM_PARTS:
            continue
        if np_words[0] in VERB_FORMS:
            continue
        return " ".join(np_words)
    return None


def is_structural(words):
    """True if a clause holds only motion verbs, fillers and sequence words (nothing to lose)."""
    return all(w in HARMLESS or w == "&" for w in words)


def osa_distance(a, b):
    """Optimal-string-alignment edit distance (insert, delete, substitute, swap neighbours)."""
    d = [[0] * (len(b) + 1) for _ in range(len(a) + 1)]
    for i in range(len(a) + 1):
        d[i][0] = i
    for j in range(len(b) + 1):
        d[0][j] = j
    for i in range(1, len(a) + 1):
        for j in range(1, len(b) + 1):
            cost = 0 if a[i - 1] == b[j - 1] else 1
            d[i][j] = min(d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost)
            if i > 1 and j > 1 and a[i - 1] == b[j - 2] and a[i - 2] == b[j - 1]:
                d[i][j] = min(d[i][j], d[i - 2][j - 2] + 1)
    return d[len(a)][len(b)]


def typo_label(word, vocabulary):
    """The label ``word`` is a misspelling of (edit distance <= 1 for words of up to five
    letters, <= 2 for longer ones; a unique nearest label), or None."""
    if len(word) < 3:
        return None
    limit = 1 if len(word) <= 5 else 2
    best = sorted((osa_distance(word, lab), lab) for lab in vocabulary if " " not in lab)
    best = [(d, lab) for d, lab in best if d <= limit and len(lab) >= 3]
    if not best or (len(best) > 1 and best[0][0] == best[1][0]):
        return None
    return best[0][1]


def _refusal(phrase, nearest):
    near = ", ".join("%s %.2f" % (lab, sim) for lab, sim in nearest[:3])
    return InstructionError("no %s in the map; nearest: %s" % (quote_input(phrase, 64), near or "(no labels)"))


def resolve_object(phrase, matcher):
    """``(object, correction)`` of a noun phrase against a map vocabulary. ``matcher`` has
    ``vocabulary`` (labels), ``nearest_labels(word)`` -> [(label, similarity)] and
    ``threshold``. Order: the label itself; a label ending the phrase ("kitchen table" ->
    table); a misspelt label (correction ``{"word", "label"}``); a phrase (or its last
    word) whose best label reaches the threshold, kept as written for grounding.
    InstructionError with the nearest labels otherwise."""
    vocab = list(matcher.vocabulary)
    words = phrase.split()
    if phrase in vocab:
        return phrase, None
    for k in range(1, len(words)):
        tail = " ".join(words[k:])
        if tail in vocab:
            return tail, None
    nearest = matcher.nearest_labels(phrase)
    semantic_ok = bool(nearest) and nearest[0][1] >= matcher.threshold
    for w in reversed(words):
        lab = typo_label(w, vocab)
        if lab and not (semantic_ok and nearest[0][0] != lab):
            return lab, {"word": phrase, "label": lab}
    if semantic_ok:
        return phrase, None
    if len(words) > 1:
        head = matcher.nearest_labels(words[-1])
        if head and head[0][1] >= matcher.threshold:
            return words[-1], None
    raise _refusal(phrase, nearest)

"""Hypothesis strategies for random, syntactically valid QSL trees."""

from __future__ import annotations

from pathlib import Path

from hypothesis import strategies as st

from reactive_gest.qsl import ast
from reactive_gest.qsl.vocabulary import (
    BASIC_CONFIGURATIONS,
    BODY_LOCATIONS,
    DISTANCES,
    FINGERS,
    MODIFIERS,
    MOVEMENT_ARITY,
    SIZES,
)

_word = st.one_of(
    st.from_regex(r"[A-Za-z\u00c0-\u00ff][A-Za-z0-9_'!.-]{0,7}", fullmatch=True),
    st.sampled_from(["up", "point", "repeat", "left-arm", "end", "hand", "wave", "f-angle"]),
)
ids = st.lists(_word, min_size=1, max_size=3).map(" ".join) | st.from_regex(
    r"[a-z][a-z #%(),]{0,8}[a-z]", fullmatch=True
)
arms = st.sampled_from([None, "left-arm", "right-arm"])


@st.composite
def directions(draw: st.DrawFn) -> ast.Direction:
    lat = draw(st.sampled_from([None, "left", "right"]))
    sag = draw(st.sampled_from([None, "forward", "backward"]))
    ver = draw(st.sampled_from([None, "up", "down"]))
    if lat is sag is ver is None:
        ver = "up"
    return ast.Direction(lat, sag, ver)  # type: ignore[arg-type]


locations = st.one_of(
    st.builds(ast.SpacePoint, directions(), st.sampled_from([None, *DISTANCES])),
    st.builds(
        ast.BodyPoint,
        st.sampled_from(["near", "contact"]),
        st.sampled_from(BODY_LOCATIONS),
        st.none() | directions(),
    ),
    st.just(ast.RelativePoint()),
    st.builds(ast.RelativePoint, directions(), st.sampled_from([None, *SIZES])),
)


@st.composite
def movements(draw: st.DrawFn) -> ast.Movement:
    primitive = draw(st.sampled_from(sorted(MOVEMENT_ARITY)))
    n, counted = MOVEMENT_ARITY[primitive]
    locs = tuple(draw(locations) for _ in range(n))
    return ast.Movement(primitive, locs, draw(st.integers(0, 10**6)) if counted else None)


modifiers = st.builds(
    ast.Modifier,
    st.sampled_from(MODIFIERS),
    st.lists(st.sampled_from(FINGERS), min_size=1, max_size=3).map(tuple),
)
configurations = st.builds(
    ast.Configuration,
    st.sampled_from(BASIC_CONFIGURATIONS),
    st.lists(modifiers, max_size=3).map(tuple),
)
orientations = st.builds(
    ast.Orientation, directions(), directions(), st.sampled_from([None, "relative", "absolute"])
)
_numbers = st.floats(-1e6, 1e6, allow_nan=False) | st.integers(-1000, 10**9).map(float)
_durations = st.builds(ast.Duration, _numbers, st.sampled_from(["ms", "sec"]))
rules = st.one_of(
    st.builds(ast.Synchro1, _numbers, ids, ids),
    st.builds(ast.Synchro2, _durations, ids, ids),
    st.builds(ast.SynchroAbs, _durations, ids),
    st.builds(ast.Repeat, st.integers(-5, 10**9), st.lists(ids, min_size=1, max_size=3).map(tuple)),
)
_rules = st.lists(rules, max_size=2).map(tuple)
_items = st.one_of(movements(), configurations, orientations)
seq_gestems = st.builds(
    ast.SeqGestem,
    st.none() | ids,
    st.lists(_items, min_size=1, max_size=4).map(tuple),
    arms,
    _rules,
)
references = st.builds(ast.Reference, ids, arms)


def _level(cls: type, children: st.SearchStrategy[object]) -> st.SearchStrategy[object]:
    kids = st.lists(children | references, max_size=3).map(tuple)
    return st.builds(cls, st.none() | ids, kids, arms, _rules)


elementary_gestures = _level(ast.ElementaryGesture, seq_gestems)
gestures = _level(ast.Gesture, elementary_gestures)
phrases = _level(ast.Phrase, gestures)
documents = st.builds(
    ast.Document,
    st.lists(st.one_of(phrases, gestures, elementary_gestures, seq_gestems), max_size=3).map(tuple),
)


def same_reading(fast: object, lark: object) -> bool:
    """Two parse results hold the same tree, spans, comments and diagnostics."""
    from reactive_gest.qsl.ast_json import to_json

    def key(r: object) -> object:
        doc = r.document  # type: ignore[attr-defined]
        tree = None if doc is None else (to_json(doc), doc.comments, doc.source)
        return tree, r.diagnostics  # type: ignore[attr-defined]

    return key(fast) == key(lark)


#: What may stand between two tokens without changing a text's meaning, for lark: blanks
#: anywhere; line ends and comments where the grammar takes them as blank space.
SEPARATORS = [
    " ",
    "  ",
    "\t",
    "\n",
    "\n\n",
    "  # note\n",
    "\n  # note\n  ",
    " #\n",
    "\r\n",
    " #\r\n",
]


@st.composite
def relaid(draw: st.DrawFn, text: str) -> str:
    """``text`` with some of the blanks between its tokens replaced by other blank text."""
    import re

    gaps = [m.span() for m in re.finditer(r"[ \t]+|(?<=[(,])|(?=[),])", text)]
    if not gaps:
        return text
    chosen = sorted(set(draw(st.lists(st.sampled_from(gaps), max_size=6))), reverse=True)
    for start, end in chosen:
        text = text[:start] + draw(st.sampled_from(SEPARATORS)) + text[end:]
    return text


_EXAMPLES = [
    p.read_text() for p in sorted((Path(__file__).parent.parent / "examples").glob("*.qsl"))
]
_TOKENS = [
    "(",
    ")",
    ",",
    "%",
    '"',
    "#",
    "\n",
    " ",
    "begin",
    "end",
    "parend",
    "point",
    "up",
    "\x00",
    "é",
    "-",
    "1e999",
    "99999999999999999999",
    "seq-gestem",
    "repeat(0)",
]


@st.composite
def mutated(draw: st.DrawFn) -> str:
    """An example with a few random edits: mostly broken, sometimes still valid."""
    text = draw(st.sampled_from(_EXAMPLES))
    for _ in range(draw(st.integers(1, 6))):
        i = draw(st.integers(0, len(text)))
        j = min(len(text), i + draw(st.integers(0, 30)))
        insert = draw(st.sampled_from(_TOKENS) | st.text(max_size=5))
        text = text[:i] + insert + text[j:]
    return text

"""Lark's parse errors turned into QSL diagnostics that say what was expected.

Also decides when a parse can go on: a misspelt word in a slot that takes a closed list
(a direction, a body location, a finger...) is reported and replaced by its closest
match, so one run reports every such slip.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass

from lark import Token
from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken

from .ast import Span
from .diagnostics import Diagnostic, did_you_mean, error, lines_of, point_span
from .vocabulary import (
    BASIC_CONFIGURATIONS,
    BODY_LOCATIONS,
    DIRECTION_AXES,
    DISTANCES,
    FINGERS,
    MODIFIERS,
    MOVEMENT_SIGNATURES,
    ORIENTATION_KINDS,
    PROXIMITIES,
    TIME_UNITS,
)


def _all_directions() -> tuple[str, ...]:
    names: list[str] = []
    for lat in (None, *DIRECTION_AXES[0]):
        for sag in (None, *DIRECTION_AXES[1]):
            for ver in (None, *DIRECTION_AXES[2]):
                words = [w for w in (lat, sag, ver) if w]
                if words:
                    names.append("-".join(words))
    return tuple(names)


@dataclass(frozen=True)
class _Slot:
    """A terminal that takes one of a closed list of words."""

    label: str
    choices: tuple[str, ...]


SLOTS: dict[str, _Slot] = {
    "DIRECTION": _Slot("a direction", _all_directions()),
    "DISTANCE": _Slot("a distance", DISTANCES),
    "PROXIMITY": _Slot("'near' or 'contact'", PROXIMITIES),
    "BODY_LOCATION": _Slot("a body location", BODY_LOCATIONS),
    "BASIC_CONFIGURATION": _Slot("a basic configuration", BASIC_CONFIGURATIONS),
    "MODIFIER": _Slot("a finger modifier", MODIFIERS),
    "FINGER": _Slot("a finger", FINGERS),
    "ORIENTATION_KIND": _Slot("'relative' or 'absolute'", ORIENTATION_KINDS),
    "TIME_UNIT": _Slot("'ms' or 'sec'", TIME_UNITS),
}
_LABELS = {
    "NUMBER": "a number",
    "WORD": "an id",
    "QUOTED": "an id",
    "_NL": "a new line",
    "$END": "the end of the file",
}
#: Keywords that open or close blocks; a near miss of one is named as such.
STRUCTURE_WORDS = (
    "begin",
    "end",
    "parbegin",
    "parend",
    "phrase",
    "gesture",
    "elementary-gesture",
    "seq-gestem",
)
CALL_WORDS = (
    *MOVEMENT_SIGNATURES,
    "point",
    "configuration",
    "orientation",
    "repeat",
    *MODIFIERS,
)


class Expectation:
    """Names lark's terminals the way a user writes them."""

    def __init__(self, literals: dict[str, str]) -> None:
        self.literals = literals  # terminal name -> the keyword or punctuation it matches

    def label(self, name: str) -> str:
        if name in SLOTS:
            return SLOTS[name].label
        if name in self.literals:
            return f"'{self.literals[name]}'"
        return _LABELS.get(name, name.lower())

    def describe(self, names: Iterable[str]) -> str:
        labels = sorted({self.label(n) for n in names})
        if not labels:
            return "nothing more"
        if len(labels) == 1:
            return labels[0]
        if len(labels) > 8:
            return ", ".join(labels[:8]) + ", ..."
        return ", ".join(labels[:-1]) + " or " + labels[-1]

    def choices(self, names: Iterable[str]) -> list[str]:
        words: list[str] = []
        for name in names:
            if name in SLOTS:
                words += SLOTS[name].choices
            elif name in self.literals and re.fullmatch(r"[a-z][\w-]*", self.literals[name]):
                words.append(self.literals[name])
        return words


@dataclass
class Recovery:
    """What to do after an error: the diagnostic, and a token to feed in its place."""

    diagnostic: Diagnostic
    replacement: Token | None = None


def _shown(value: str, limit: int = 40) -> str:
    """A token as a message quotes it: escaped, and cut when long."""
    cut = value if len(value) <= limit else value[:limit] + "..."
    return "'" + repr(cut)[1:-1].replace("\\'", "'") + "'"


def _token_span(source: str, tok: Token) -> Span:
    return point_span(source, tok.line or 1, tok.column or 1, len(str(tok)))


def explain(exc: UnexpectedInput, source: str, text: str, names: Expectation) -> Recovery:
    """One diagnostic for one lark error, and a replacement token when the slip is a word."""
    if isinstance(exc, UnexpectedToken):
        return _explain_token(exc, source, text, names)
    if isinstance(exc, UnexpectedCharacters):
        pos = exc.pos_in_stream or 0
        ch = text[pos] if pos < len(text) else ""
        shown = repr(ch) if ch.isprintable() else f"U+{ord(ch):04X}" if ch else "end of file"
        expected = names.describe(exc.allowed or ())
        span = point_span(source, exc.line, exc.column)
        return Recovery(error(f"unexpected character {shown}; expected {expected}", span))
    assert isinstance(exc, UnexpectedEOF)
    return Recovery(_eof(exc.expected, source, text, names, None))


def _explain_token(exc: UnexpectedToken, source: str, text: str, names: Expectation) -> Recovery:
    tok = exc.token
    expected = set(exc.accepts or exc.expected)
    if tok.type == "$END":
        stack = _open_blocks(exc)
        return Recovery(_eof(expected, source, text, names, stack))
    span = _token_span(source, tok)
    misspelt = _misspelt_structure(exc, source, text)
    if misspelt:
        return Recovery(misspelt)
    slots = [n for n in expected if n in SLOTS]
    if slots and re.fullmatch(r"[\w-]+", str(tok)):
        hint = did_you_mean(str(tok), names.choices(slots))
        diag = error(f"{_shown(str(tok))} is not {names.describe(slots)}", span, hint=hint)
        if hint:
            slot = next(n for n in slots if hint.split("'")[1] in SLOTS[n].choices)
            replacement = Token.new_borrow_pos(slot, hint.split("'")[1], tok)
            return Recovery(diag, replacement)
        return Recovery(diag)
    word = _previous_token(exc)
    if str(tok) == "(" and word is not None and word.type == "WORD":
        hint = did_you_mean(str(word), CALL_WORDS)
        return Recovery(error(f"unknown primitive '{word}'", _token_span(source, word), hint))
    found = _shown(str(tok)) if tok.type != "_NL" else "the end of the line"
    message = f"unexpected {found}; expected {names.describe(expected)}"
    hint = did_you_mean(str(tok), names.choices(expected)) if tok.type == "WORD" else None
    hint = hint or _arity_hint(text, tok)
    return Recovery(error(message, span, hint=hint, related=_block_notes(exc, source)))


def _eof(
    expected: Iterable[str], source: str, text: str, names: Expectation, stack: list[Token] | None
) -> Diagnostic:
    lines = lines_of(text) or ("",)
    span = point_span(source, len(lines), len(lines[-1]) + 1)
    if stack:
        opener = stack[-1]
        level = _level_after(text, opener)
        closer = "parend elementary-gesture" if opener == "parbegin" else f"end {level}"
        return error(
            f"unexpected end of file: the {level} begun at {opener.line}:{opener.column} "
            f"is not closed",
            span,
            hint=f"add '{closer}'",
        )
    return error(f"unexpected end of file; expected {names.describe(expected)}", span)


def _open_blocks(exc: UnexpectedInput) -> list[Token]:
    """The 'begin'/'parbegin' tokens still open on the parser's stack, outermost first."""
    parser = getattr(exc, "interactive_parser", None)
    if parser is None:
        return []
    stack = parser.parser_state.value_stack
    return [v for v in stack if isinstance(v, Token) and str(v) in ("begin", "parbegin")]


def _previous_token(exc: UnexpectedToken) -> Token | None:
    """The token read just before the unexpected one."""
    parser = getattr(exc, "interactive_parser", None)
    stack = parser.parser_state.value_stack if parser is not None else []
    last = stack[-1] if stack else None
    return last if isinstance(last, Token) else None


def _block_notes(exc: UnexpectedInput, source: str) -> tuple[tuple[str, Span], ...]:
    opened = _open_blocks(exc)
    if not opened:
        return ()
    tok = opened[-1]
    return (("inside the block begun", point_span(source, tok.line or 1, tok.column or 1)),)


def _level_after(text: str, opener: Token) -> str:
    rest = text[(opener.end_pos or 0) :].split(None, 1)
    return rest[0] if rest and rest[0] in STRUCTURE_WORDS else "block"


def _misspelt_structure(exc: UnexpectedToken, source: str, text: str) -> Diagnostic | None:
    """A near miss of a block keyword at the start of the error's line or the two before."""
    lines = lines_of(text)
    line_no = exc.token.line or 1
    for number in range(line_no, max(0, line_no - 3), -1):
        if number > len(lines):
            continue
        line = lines[number - 1]
        for match in re.finditer(r"[^\s(),\"#%]+", line[:60]):
            word = match.group()
            if word in STRUCTURE_WORDS or word.lower() != word:
                continue
            hint = did_you_mean(word, STRUCTURE_WORDS)
            if hint:
                span = point_span(source, number, match.start() + 1, len(word))
                return error(f"unknown keyword '{word}'", span, hint=hint)
            break
    return None


def _arity_hint(text: str, tok: Token) -> str | None:
    """When the error sits inside a call, recall that call's signature."""
    pos = tok.start_pos or 0
    depth = 0
    for i in range(pos - 1, max(-1, pos - 2000), -1):
        ch = text[i]
        if ch == ")":
            depth += 1
        elif ch == "(":
            if depth == 0:
                match = re.search(r"([\w-]+)\s*$", text[max(0, i - 40) : i])
                name = match.group(1) if match else ""
                if name in MOVEMENT_SIGNATURES:
                    return f"{name} takes {MOVEMENT_SIGNATURES[name]}"
                if name == "point":
                    return (
                        "point takes (direction[, distance]) or "
                        "(near|contact, body-location[, direction])"
                    )
                if name == "orientation":
                    return "orientation takes (palm, metacarpus[, relative|absolute])"
                if name == "configuration":
                    return "configuration takes (basic[, modifier(fingers) ...])"
                return None
            depth -= 1
    return None

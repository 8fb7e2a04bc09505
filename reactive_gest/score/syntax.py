"""Lark's parse errors on a .score text, turned into diagnostics that say what was expected.

The contextual lexer only tries the terminals the parser can take next, so a misspelt
keyword shows up as characters no terminal matches: the whole word is then quoted and
the closest expected word suggested.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from typing import Final

from lark import Token
from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken

from ..qsl.diagnostics import Diagnostic, did_you_mean, error, lines_of, point_span

_LABELS: Final[dict[str, str]] = {
    "STRING": "a quoted key",
    "NUMBER": "a number",
    "QUANTITY": "a number with its unit",
    "VECTOR": "a vector",
    "UNIT": "a unit",
    "LEVEL": "a level",
    "ARM": "'left-arm' or 'right-arm'",
    "CHAIN": "a chain",
    "ORIGIN": "an origin (path:line:column)",
    "FRAME": "'relative' or 'absolute'",
    "COARTICULATED": "'coarticulated'",
    "_NL": "the end of the line",
    "$END": "the end of the file",
}
#: The words a terminal that takes a closed list of words accepts.
_WORDS: Final[dict[str, tuple[str, ...]]] = {
    "LEVEL": ("phrase", "gesture", "elementary-gesture", "seq-gestem"),
    "ARM": ("left-arm", "right-arm"),
    "CHAIN": tuple(f"{s}-{c}" for s in ("left", "right") for c in ("arm", "wrist", "hand")),
    "FRAME": ("relative", "absolute"),
    "COARTICULATED": ("coarticulated",),
}
_WORD = re.compile(r"[^\s(),\"#]+")
_NUMBER = re.compile(r"[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?")
_UNITLESS_VECTOR = re.compile(
    r"(?:spatial|configuration)\s*(\([^)]*\))\s+(?:accuracy|window|from)\b"
)
_HINTS = {
    "QUANTITY": "write the unit after the number: m, cm or mm; s or ms; rad or deg; %",
    "VECTOR": "a vector is numbers in parentheses, separated by commas: (0.1, 0.3, 1.2)",
}


class Names:
    """Names lark's terminals the way a user writes them."""

    def __init__(self, literals: dict[str, str]) -> None:
        self.literals = literals  # terminal name -> the keyword or punctuation it matches

    def label(self, name: str) -> str:
        if name in self.literals:
            return f"'{self.literals[name]}'"
        return _LABELS.get(name, name.lower())

    def describe(self, names: Iterable[str]) -> str:
        labels = sorted({self.label(n) for n in names})
        if not labels:
            return "nothing more"
        if len(labels) == 1:
            return labels[0]
        if len(labels) > 10:
            return ", ".join(labels[:10]) + ", ..."
        return ", ".join(labels[:-1]) + " or " + labels[-1]

    def words(self, names: Iterable[str]) -> list[str]:
        out: list[str] = []
        for name in names:
            if name in _WORDS:
                out += _WORDS[name]
            elif name in self.literals and re.fullmatch(r"[a-z][\w-]*", self.literals[name]):
                out.append(self.literals[name])
        return out


def _shown(value: str, limit: int = 40) -> str:
    cut = value if len(value) <= limit else value[:limit] + "..."
    return "'" + repr(cut)[1:-1].replace("\\'", "'") + "'"


def explain(exc: UnexpectedInput, source: str, text: str, names: Names) -> Diagnostic:
    """One diagnostic for one lark error."""
    if isinstance(exc, UnexpectedCharacters):
        return _characters(exc, source, text, names)
    if isinstance(exc, UnexpectedToken):
        return _token(exc, source, text, names)
    assert isinstance(exc, UnexpectedEOF)
    return _end(exc.expected, source, text, names)


def _characters(exc: UnexpectedCharacters, source: str, text: str, names: Names) -> Diagnostic:
    pos = exc.pos_in_stream or 0
    allowed = set(exc.allowed or ())
    expected = names.describe(allowed)
    match = _WORD.match(text, pos)
    if match is None:
        ch = text[pos] if pos < len(text) else ""
        shown = repr(ch) if ch.isprintable() else f"U+{ord(ch):04X}" if ch else "end of file"
        span = point_span(source, exc.line, exc.column)
        hint = _HINTS["VECTOR"] if ch == "(" and "VECTOR" in allowed else None
        return error(f"unexpected character {shown}; expected {expected}", span, hint=hint)
    word = match.group()
    span = point_span(source, exc.line, exc.column, len(word))
    line = lines_of(text)[exc.line - 1] if 0 < exc.line <= len(lines_of(text)) else ""
    hint = _hint(word, allowed, line) or did_you_mean(word, names.words(allowed))
    return error(f"unexpected {_shown(word)}; expected {expected}", span, hint=hint)


def _token(exc: UnexpectedToken, source: str, text: str, names: Names) -> Diagnostic:
    tok: Token = exc.token
    expected = set(exc.accepts or exc.expected)
    if tok.type == "$END":
        return _end(expected, source, text, names)
    # The whole word the token begins (`rigth-arm`, of which the lexer read `rigth`).
    match = _WORD.match(text, tok.start_pos or 0) if tok.type != "_NL" else None
    word = match.group() if match and str(tok) and match.group().startswith(str(tok)) else str(tok)
    found = "end of line" if tok.type == "_NL" else _shown(word)
    span = point_span(source, tok.line or 1, tok.column or 1, len(word.split("\n")[0]))
    hint = did_you_mean(word, names.words(expected)) if tok.type != "_NL" else None
    line_no = tok.line or 1
    line = lines_of(text)[line_no - 1] if line_no <= len(lines_of(text)) else ""
    hint = _hint(word, expected, line) or hint
    if "SCORE" in expected:
        hint = 'a score file begins with the line: score root "KEY"'
    return error(f"unexpected {found}; expected {names.describe(expected)}", span, hint=hint)


def _hint(word: str, expected: set[str], line: str) -> str | None:
    """A missing unit: after a number where a quantity belongs, or after a vector (whose
    unit slot then took the next keyword)."""
    if "QUANTITY" in expected and _NUMBER.fullmatch(word):
        return _HINTS["QUANTITY"]
    match = _UNITLESS_VECTOR.search(line)
    if match:
        return f"write the unit after the vector: {match[1]} {'m' if match[0][0] == 's' else 'rad'}"
    return None


def _end(expected: Iterable[str], source: str, text: str, names: Names) -> Diagnostic:
    # lines as the lexer counts them, ended by "\n" alone (a lone "\r" is not a break)
    lines = text.split("\n")
    if len(lines) > 1 and not lines[-1]:
        lines.pop()
    span = point_span(source, len(lines), len(lines[-1].rstrip("\r")) + 1)
    return error(f"unexpected end of file; expected {names.describe(expected)}", span)

"""Reading the tokens of a .score text: numbers with their units, vectors, strings,
origins; and the per-parse state the transformer's callbacks share.

Spans are kept as (first token, last token) pairs and made into Spans only for a message
or a lookup: a large file records tens of thousands of places and reports few.
"""

from __future__ import annotations

import json
import re
from contextvars import ContextVar
from dataclasses import dataclass, field
from typing import Any, cast

from lark import Token

from ..qsl.ast import Position, Span
from ..qsl.diagnostics import Diagnostic, error
from . import model as m
from .locate import SpanTable
from .units import Dimension, UnitError, read_number, read_quantity

#: Digits allowed in the whole numbers of `repeat` and of origins.
_MAX_INT_DIGITS = 10
_IN_VECTOR = re.compile(r"[^\s(),]+")
_QUANTITY = re.compile(r"([+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?)[ \t]*(.*)")


@dataclass
class ParseState:
    """What one parse collects."""

    source: str
    diagnostics: list[Diagnostic] = field(default_factory=list)
    table: SpanTable = field(init=False)
    parts: int = 0

    def __post_init__(self) -> None:
        self.table = SpanTable(self.source)


CURRENT: ContextVar[ParseState] = ContextVar("score_parse_state")


#: Where a clause stands, as its first and last tokens: made a Span only when needed.
Where = tuple[Token, Token]


@dataclass(frozen=True)
class Clause:
    """One clause of a part: its aspect name, its value and where it stands."""

    aspect: str
    value: Any
    span: Where
    spans: tuple[tuple[str, int, Where], ...] = ()


@dataclass(frozen=True)
class TargetLine:
    target: m.Target
    span: Where
    spans: tuple[tuple[str, Where], ...]


def tok_span(source: str, tok: Token, start: int = 0, length: int | None = None) -> Span:
    """The span of a token, or of ``length`` characters from offset ``start`` in it."""
    line, col = tok.line or 1, (tok.column or 1) + start
    if length is None:
        return Span(source, Position(line, col), Position(tok.end_line or 1, tok.end_column or 1))
    return Span(source, Position(line, col), Position(line, col + max(1, length)))


class TokenReader:
    """Turns tokens into values, reporting problems into the parse in progress."""

    @property
    def state(self) -> ParseState:
        return CURRENT.get()

    # ---- helpers ------------------------------------------------------------------

    def _span(self, tok: Token) -> Where:
        return (tok, tok)

    def _over(self, first: Token, last: Token | Where) -> Where:
        return (first, last if isinstance(last, Token) else last[1])

    def report(self, message: str, where: Span | Where, hint: str | None = None) -> None:
        span = where if isinstance(where, Span) else self.state.table.resolve(where)
        self.state.diagnostics.append(error(message, span, hint=hint))

    def _number(self, text: str, tok: Token) -> float:
        try:
            return read_number(text)
        except ValueError as exc:
            self.report(str(exc), self._span(tok))
            return 0.0

    def _quantity(self, tok: Token, dimension: Dimension, unit: Token | None = None) -> float:
        """A QUANTITY token, or a NUMBER token with a separate unit."""
        text = str(tok)
        if unit is None:
            match = _QUANTITY.fullmatch(text)
            assert match is not None  # the grammar's pattern is the same
            number, unit_text = match[1], match[2]
        else:
            number, unit_text = text, str(unit)
        try:
            return read_quantity(number, unit_text, dimension)
        except UnitError as exc:
            if unit is None:
                start = len(text) - len(unit_text)
                self.report(str(exc), tok_span(self.state.source, tok, start, len(unit_text)))
            else:
                self.report(str(exc), self._span(unit))
        except ValueError as exc:
            self.report(str(exc), tok_span(self.state.source, tok, 0, len(number)))
        return 0.0

    def _whole(self, text: str, tok: Token, what: str) -> int:
        digits = text.lstrip("+-")
        if not digits.isdigit() or text.startswith("-+") or text.startswith("+-"):
            self.report(f"{what} must be a whole number, not {text}", self._span(tok))
            return 1
        if len(digits) > _MAX_INT_DIGITS:
            self.report(f"{what} {text} is too large", self._span(tok))
            return 1
        return int(text)

    def _string(self, tok: Token | str) -> str:
        return cast(str, json.loads(str(tok)))

    def _origin(self, tok: Token) -> m.Origin:
        path, line, column = str(tok).rsplit(":", 2)
        if path.startswith('"'):
            path = self._string(path)
        return m.Origin(
            path, self._whole(line, tok, "origin line"), self._whole(column, tok, "origin column")
        )

    def _numbers(self, tok: Token) -> list[Token]:
        """The numbers of a VECTOR token, each a token at its own column."""
        line, col = tok.line or 1, tok.column or 1
        return [
            Token("NUMBER", n[0], None, line, col + n.start(), line, col + n.end())
            for n in _IN_VECTOR.finditer(str(tok))
        ]

    def _vector(
        self, tok: Token, what: str, dimension: Dimension | None, unit: Token | None
    ) -> m.Vec3:
        numbers = self._numbers(tok)
        if len(numbers) != 3:
            self.report(f"{what} takes 3 numbers (x, y, z), found {len(numbers)}", self._span(tok))
            return (0.0, 0.0, 0.0)
        if dimension is None or unit is None:
            x, y, z = (self._number(str(n), n) for n in numbers)
        else:
            x, y, z = (self._quantity(n, dimension, unit) for n in numbers)
        return (x, y, z)

"""Builds the Score inside lark's parser callbacks, recording where everything stands.

The transformer is embedded in the LALR parser (no parse tree is built: that halves the
time of a large file), so one instance serves every parse; the state of the current parse
(its source name, diagnostics and spans) lives in a context variable. Nothing here raises
on user input: a wrong unit, a duplicate clause or a target before its track line becomes
a diagnostic and the part is still built, so one run reports them all.
"""

from __future__ import annotations

import json
import re
from contextvars import ContextVar
from dataclasses import dataclass, field
from typing import Any, cast

from lark import Token, Transformer

from ..qsl.ast import Position, Span
from ..qsl.diagnostics import Diagnostic, error
from . import model as m
from .locate import SCORE, WHOLE, SpanTable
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
class _Clause:
    """One clause of a part: its aspect name, its value and where it stands."""

    aspect: str
    value: Any
    span: Where
    spans: tuple[tuple[str, int, Where], ...] = ()


@dataclass(frozen=True)
class _TargetLine:
    target: m.Target
    span: Where
    spans: tuple[tuple[str, Where], ...]


def tok_span(source: str, tok: Token, start: int = 0, length: int | None = None) -> Span:
    """The span of a token, or of ``length`` characters from offset ``start`` in it."""
    line, col = tok.line or 1, (tok.column or 1) + start
    if length is None:
        return Span(source, Position(line, col), Position(tok.end_line or 1, tok.end_column or 1))
    return Span(source, Position(line, col), Position(line, col + max(1, length)))


class ToScore(Transformer[Token, m.Score | None]):
    """The parser's callbacks, one per rule; ``state`` is the parse in progress."""

    @property
    def state(self) -> ParseState:
        return CURRENT.get()

    # ---- helpers ------------------------------------------------------------------

    def _span(self, tok: Token) -> Where:
        return (tok, tok)

    def _over(self, first: Token, last: Token | Where) -> Where:
        return (first, last if isinstance(last, Token) else last[1])

    def _error(self, message: str, where: Span | Where, hint: str | None = None) -> None:
        span = where if isinstance(where, Span) else self.state.table.resolve(where)
        self.state.diagnostics.append(error(message, span, hint=hint))

    def _number(self, text: str, tok: Token) -> float:
        try:
            return read_number(text)
        except ValueError as exc:
            self._error(str(exc), self._span(tok))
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
                self._error(str(exc), tok_span(self.state.source, tok, start, len(unit_text)))
            else:
                self._error(str(exc), self._span(unit))
        except ValueError as exc:
            self._error(str(exc), tok_span(self.state.source, tok, 0, len(number)))
        return 0.0

    def _whole(self, text: str, tok: Token, what: str) -> int:
        digits = text.lstrip("+-")
        if not digits.isdigit() or text.startswith("-+") or text.startswith("+-"):
            self._error(f"{what} must be a whole number, not {text}", self._span(tok))
            return 1
        if len(digits) > _MAX_INT_DIGITS:
            self._error(f"{what} {text} is too large", self._span(tok))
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
            self._error(f"{what} takes 3 numbers (x, y, z), found {len(numbers)}", self._span(tok))
            return (0.0, 0.0, 0.0)
        if dimension is None or unit is None:
            x, y, z = (self._number(str(n), n) for n in numbers)
        else:
            x, y, z = (self._quantity(n, dimension, unit) for n in numbers)
        return (x, y, z)

    # ---- clauses ------------------------------------------------------------------

    def score_head(self, children: list[Token]) -> str:
        self.state.table.add(SCORE, "root", self._span(children[0]))
        return self._string(children[0])

    def name(self, children: list[Token]) -> _Clause:
        return _Clause("name", self._string(children[1]), self._over(children[0], children[1]))

    def repeat(self, children: list[Token]) -> _Clause:
        value = self._whole(str(children[1]), children[1], "repeat")
        return _Clause("repeat", value, self._over(children[0], children[1]))

    def origin(self, children: list[Token]) -> _Clause:
        return _Clause("origin", self._origin(children[1]), self._over(children[0], children[1]))

    def estimate(self, children: list[Token]) -> _Clause:
        start, duration = self._quantity(children[2], "time"), self._quantity(children[4], "time")
        return _Clause(
            "estimate", m.Estimate(start, duration), self._over(children[0], children[4])
        )

    def children(self, children: list[Token]) -> _Clause:
        keys = tuple(self._string(t) for t in children[1:])
        spans = tuple(("children", i, self._span(t)) for i, t in enumerate(children[1:]))
        return _Clause("children", keys, self._over(children[0], children[-1]), spans)

    def track(self, children: list[Token]) -> _Clause:
        chain = cast(m.Chain, str(children[1]))
        spans = (("chain", WHOLE, self._span(children[1])),)
        value = (chain, len(children) > 2)
        return _Clause("track", value, self._over(children[0], children[-1]), spans)

    # ---- triggers -----------------------------------------------------------------

    def start_clause(self, children: list[Any]) -> _Clause:
        inner = cast(_Clause, children[1])
        return _Clause("start", inner.value, self._over(children[0], inner.span), inner.spans)

    def with_parent(self, children: list[Token]) -> _Clause:
        return _Clause("start", m.WithParent(), self._span(children[0]))

    def after_end(self, children: list[Token]) -> _Clause:
        ref = ("start.ref", WHOLE, self._span(children[1]))
        value = m.AfterEnd(self._string(children[1]))
        return _Clause("start", value, self._over(children[0], children[1]), (ref,))

    def after_start(self, children: list[Token]) -> _Clause:
        spans = [("start.ref", WHOLE, self._span(children[1]))]
        delay = 0.0
        if len(children) > 2:
            delay = self._quantity(children[3], "time")
            spans.append(("start.delay", WHOLE, self._span(children[3])))
        value = m.AfterStart(self._string(children[1]), delay)
        return _Clause("start", value, self._over(children[0], children[-1]), tuple(spans))

    def at_progress(self, children: list[Token]) -> _Clause:
        spans = (
            ("start.ref", WHOLE, self._span(children[1])),
            ("start.fraction", WHOLE, self._span(children[2])),
        )
        value = m.AtProgress(self._string(children[1]), self._quantity(children[2], "fraction"))
        return _Clause("start", value, self._over(children[0], children[2]), spans)

    def at_time(self, children: list[Token]) -> _Clause:
        spans = (("start.seconds", WHOLE, self._span(children[1])),)
        value = m.AtTime(self._quantity(children[1], "time"))
        return _Clause("start", value, self._over(children[0], children[1]), spans)

    # ---- targets ------------------------------------------------------------------

    def accuracy(self, children: list[Token]) -> _Clause:
        return _Clause("accuracy", children[1], self._over(children[0], children[1]))

    def window(self, children: list[Token]) -> _Clause:
        return _Clause("window", children[1], self._over(children[0], children[1]))

    def _options(self, options: list[_Clause], angular: bool) -> dict[str, Any]:
        """accuracy, window and from, each at most once, converted to SI units."""
        found: dict[str, _Clause] = {}
        for opt in options:
            if opt.aspect in found:
                word = "from" if opt.aspect == "origin" else opt.aspect
                self._error(f"'{word}' is given twice for this target", opt.span)
            else:
                found[opt.aspect] = opt
        values: dict[str, Any] = {}
        if "accuracy" in found:
            dim: Dimension = "angle" if angular else "length"
            values["accuracy"] = self._quantity(found["accuracy"].value, dim)
        if "window" in found:
            values["window"] = self._quantity(found["window"].value, "time")
        if "origin" in found:
            values["origin"] = found["origin"].value
        return values

    def _line(
        self, children: list[Any], target: m.Target, spans: list[tuple[str, Where]]
    ) -> _TargetLine:
        options = [c for c in children if isinstance(c, _Clause)]
        spans += [("target." + o.aspect, o.span) for o in options]
        last = options[-1].span if options else children[-1]
        return _TargetLine(target, self._over(children[0], last), tuple(spans))

    def spatial(self, children: list[Any]) -> _TargetLine:
        options = children[3:]
        position = self._vector(children[1], "a position", "length", children[2])
        values = self._options(options, angular=False)
        if "accuracy" not in values:
            span = self._over(children[0], children[-1] if not options else options[-1].span)
            self._error("a spatial target needs an accuracy (e.g. 'accuracy 0.02 m')", span)
            values["accuracy"] = 0.01
        target = m.SpatialTarget(position, **values)
        return self._line(children, target, [("target.position", self._span(children[1]))])

    def orientation(self, children: list[Any]) -> _TargetLine:
        palm = self._vector(children[2], "a palm direction", None, None)
        metacarpus = self._vector(children[4], "a metacarpus direction", None, None)
        rest = children[5:]
        frame: m.Frame = "relative"
        if rest and isinstance(rest[0], Token):
            frame = cast(m.Frame, str(rest[0]))
        options = [c for c in rest if isinstance(c, _Clause)]
        target = m.OrientationTarget(palm, metacarpus, frame, **self._options(options, True))
        spans = [
            ("target.palm", self._span(children[2])),
            ("target.metacarpus", self._span(children[4])),
        ]
        return self._line(children, target, spans)

    def configuration(self, children: list[Any]) -> _TargetLine:
        vec, unit = children[1], children[2]
        angles = tuple(self._quantity(n, "angle", unit) for n in self._numbers(vec))
        target = m.ConfigurationTarget(angles, **self._options(children[3:], angular=True))
        return self._line(children, target, [("target.angles", self._span(vec))])

    # ---- parts and the score --------------------------------------------------------

    def part(self, children: list[Any]) -> m.Part:
        from .assemble import assemble_part

        state = self.state
        index = state.parts
        state.parts += 1
        key_tok, level_tok, arm_tok, *items = children
        for aspect, tok in (
            ("part", key_tok),
            ("key", key_tok),
            ("level", level_tok),
            ("arm", arm_tok),
        ):
            state.table.add(index, aspect, self._span(tok))
        head = (self._string(key_tok), str(level_tok), str(arm_tok).split("-")[0])
        return assemble_part(self, index, head, items)

    def start(self, children: list[Any]) -> m.Score:
        root, *parts = children
        return m.Score(cast(str, root), tuple(cast(list[m.Part], parts)))

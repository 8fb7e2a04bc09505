"""Turns lark's parse tree of a .score text into a Score, recording where everything stands.

Nothing here raises on user input: a wrong unit, a duplicate clause or a target before its
track line becomes a diagnostic and the part is still built, so one run reports them all.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any, cast

from lark import Token, Transformer, v_args
from lark.tree import Meta

from ..qsl.ast import Position, Span
from ..qsl.diagnostics import Diagnostic, error
from . import model as m
from .locate import SCORE, WHOLE, SpanTable
from .units import Dimension, UnitError, read_number, read_quantity

#: Digits allowed in the whole numbers of `repeat` and of origins.
_MAX_INT_DIGITS = 10


@dataclass(frozen=True)
class _Qty:
    number: Token
    unit: Token


@dataclass(frozen=True)
class _Clause:
    """One clause of a part: its aspect name, its value and where it stands."""

    aspect: str
    value: Any
    span: Span
    spans: tuple[tuple[str, int, Span], ...] = ()


@dataclass(frozen=True)
class _TargetLine:
    target: m.Target
    span: Span
    spans: tuple[tuple[str, Span], ...]


@v_args(meta=True)
class ToScore(Transformer[Token, m.Score | None]):
    """One instance per parse: it collects that parse's diagnostics and spans."""

    def __init__(self, source: str) -> None:
        super().__init__(visit_tokens=False)
        self.source = source
        self.diagnostics: list[Diagnostic] = []
        self.table = SpanTable(source)
        self._parts = 0

    # ---- helpers ------------------------------------------------------------------

    def _span(self, tok: Token) -> Span:
        return Span(
            self.source,
            Position(tok.line or 1, tok.column or 1),
            Position(tok.end_line or 1, tok.end_column or 1),
        )

    def _meta(self, meta: Meta) -> Span:
        if getattr(meta, "empty", True):
            return Span(self.source, Position(1, 1), Position(1, 2))
        return Span(
            self.source,
            Position(meta.line, meta.column),
            Position(meta.end_line, meta.end_column),
        )

    def _error(self, message: str, span: Span, hint: str | None = None) -> None:
        self.diagnostics.append(error(message, span, hint=hint))

    def _number(self, tok: Token) -> float:
        try:
            return read_number(str(tok))
        except ValueError as exc:
            self._error(str(exc), self._span(tok))
            return 0.0

    def _quantity(self, qty: _Qty, dimension: Dimension) -> float:
        try:
            return read_quantity(str(qty.number), str(qty.unit), dimension)
        except UnitError as exc:
            self._error(str(exc), self._span(qty.unit))
            return 0.0
        except ValueError as exc:
            self._error(str(exc), self._span(qty.number))
            return 0.0

    def _whole(self, tok: Token, what: str) -> int:
        text = str(tok).lstrip("+")
        digits = text.lstrip("-")
        if not digits.isdigit():
            self._error(f"{what} must be a whole number, not {tok}", self._span(tok))
            return 1
        if len(digits) > _MAX_INT_DIGITS:
            self._error(f"{what} {tok} is too large", self._span(tok))
            return 1
        return int(text)

    def _string(self, tok: Token) -> str:
        return cast(str, json.loads(str(tok)))

    def _origin(self, tok: Token) -> m.Origin:
        path, line, column = str(tok).rsplit(":", 2)
        if path.startswith('"'):
            path = self._string(Token("STRING", path))
        return m.Origin(path, self._whole_text(line, tok), self._whole_text(column, tok))

    def _whole_text(self, text: str, tok: Token) -> int:
        if len(text) > _MAX_INT_DIGITS:
            self._error(f"origin line or column {text} is too large", self._span(tok))
            return 1
        return int(text)

    def _three(self, vec: tuple[tuple[Token, ...], Span], what: str) -> tuple[Token, ...]:
        numbers, span = vec
        if len(numbers) != 3:
            self._error(f"{what} takes 3 numbers (x, y, z), found {len(numbers)}", span)
            return (Token("NUMBER", "0"),) * 3
        return numbers

    def _vector(self, vec: tuple[tuple[Token, ...], Span], what: str) -> m.Vec3:
        x, y, z = (self._number(n) for n in self._three(vec, what))
        return (x, y, z)

    # ---- small rules --------------------------------------------------------------

    def quantity(self, meta: Meta, children: list[Token]) -> _Qty:
        return _Qty(children[0], children[1])

    def vector(self, meta: Meta, children: list[Token]) -> tuple[tuple[Token, ...], Span]:
        return tuple(children), self._meta(meta)

    direction = vector

    def score_head(self, meta: Meta, children: list[Token]) -> str:
        self.table.add(SCORE, "root", self._span(children[0]))
        return self._string(children[0])

    def name(self, meta: Meta, children: list[Token]) -> _Clause:
        return _Clause("name", self._string(children[0]), self._meta(meta))

    def repeat(self, meta: Meta, children: list[Token]) -> _Clause:
        return _Clause("repeat", self._whole(children[0], "repeat"), self._meta(meta))

    def origin(self, meta: Meta, children: list[Token]) -> _Clause:
        return _Clause("origin", self._origin(children[0]), self._meta(meta))

    def estimate(self, meta: Meta, children: list[_Qty]) -> _Clause:
        start, duration = (self._quantity(q, "time") for q in children)
        return _Clause("estimate", m.Estimate(start, duration), self._meta(meta))

    def children(self, meta: Meta, children: list[Token]) -> _Clause:
        keys = tuple(self._string(t) for t in children)
        spans = tuple(("children", i, self._span(t)) for i, t in enumerate(children))
        return _Clause("children", keys, self._meta(meta), spans)

    def track(self, meta: Meta, children: list[Token]) -> _Clause:
        coarticulated = len(children) > 1
        chain = cast(m.Chain, str(children[0]))
        spans = (("chain", WHOLE, self._span(children[0])),)
        return _Clause("track", (chain, coarticulated), self._meta(meta), spans)

    # ---- triggers -----------------------------------------------------------------

    def start_clause(self, meta: Meta, children: list[_Clause]) -> _Clause:
        inner = children[0]
        return _Clause("start", inner.value, self._meta(meta), inner.spans)

    def with_parent(self, meta: Meta, children: list[Any]) -> _Clause:
        return _Clause("start", m.WithParent(), self._meta(meta))

    def after_end(self, meta: Meta, children: list[Token]) -> _Clause:
        ref = ("start.ref", WHOLE, self._span(children[0]))
        return _Clause("start", m.AfterEnd(self._string(children[0])), self._meta(meta), (ref,))

    def after_start(self, meta: Meta, children: list[Any]) -> _Clause:
        spans = [("start.ref", WHOLE, self._span(children[0]))]
        delay = 0.0
        if len(children) > 1:
            delay = self._quantity(children[1], "time")
            spans.append(("start.delay", WHOLE, self._span(children[1].number)))
        value = m.AfterStart(self._string(children[0]), delay)
        return _Clause("start", value, self._meta(meta), tuple(spans))

    def at_progress(self, meta: Meta, children: list[Any]) -> _Clause:
        spans = (
            ("start.ref", WHOLE, self._span(children[0])),
            ("start.fraction", WHOLE, self._span(children[1].number)),
        )
        fraction = self._quantity(children[1], "fraction")
        value = m.AtProgress(self._string(children[0]), fraction)
        return _Clause("start", value, self._meta(meta), spans)

    def at_time(self, meta: Meta, children: list[_Qty]) -> _Clause:
        spans = (("start.seconds", WHOLE, self._span(children[0].number)),)
        value = m.AtTime(self._quantity(children[0], "time"))
        return _Clause("start", value, self._meta(meta), spans)

    # ---- targets ------------------------------------------------------------------

    def _options(self, options: list[_Clause], angular: bool) -> dict[str, Any]:
        """accuracy, window and from, each at most once, converted to SI units."""
        found: dict[str, Any] = {}
        for opt in options:
            if opt.aspect in found:
                self._error(f"'{opt.aspect}' is given twice for this target", opt.span)
                continue
            found[opt.aspect] = opt
        values: dict[str, Any] = {}
        if "accuracy" in found:
            values["accuracy"] = self._quantity(found["accuracy"].value, _acc_dim(angular))
        if "window" in found:
            values["window"] = self._quantity(found["window"].value, "time")
        if "origin" in found:
            values["origin"] = found["origin"].value
        return values

    def _option_spans(self, options: list[_Clause]) -> list[tuple[str, Span]]:
        return [("target." + o.aspect, o.span) for o in options]

    def accuracy(self, meta: Meta, children: list[_Qty]) -> _Clause:
        return _Clause("accuracy", children[0], self._meta(meta))

    def window(self, meta: Meta, children: list[_Qty]) -> _Clause:
        return _Clause("window", children[0], self._meta(meta))

    def spatial(self, meta: Meta, children: list[Any]) -> _TargetLine:
        vec, unit, options = children[0], children[1], children[2:]
        x, y, z = (self._quantity(_Qty(t, unit), "length") for t in self._three(vec, "a position"))
        position = (x, y, z)
        values = self._options(options, angular=False)
        span = self._meta(meta)
        if "accuracy" not in values:
            self._error("a spatial target needs an accuracy (e.g. 'accuracy 0.02 m')", span)
            values["accuracy"] = 0.01
        spans = [("target.position", vec[1]), *self._option_spans(options)]
        return _TargetLine(m.SpatialTarget(position, **values), span, tuple(spans))

    def orientation(self, meta: Meta, children: list[Any]) -> _TargetLine:
        palm_vec, meta_vec, rest = children[0], children[1], children[2:]
        frame: m.Frame = "relative"
        if rest and isinstance(rest[0], Token):
            frame = cast(m.Frame, str(rest[0]))
            rest = rest[1:]
        palm = self._vector(palm_vec, "a palm direction")
        metacarpus = self._vector(meta_vec, "a metacarpus direction")
        values = self._options(rest, angular=True)
        spans = [
            ("target.palm", palm_vec[1]),
            ("target.metacarpus", meta_vec[1]),
            *self._option_spans(rest),
        ]
        target = m.OrientationTarget(palm, metacarpus, frame, **values)
        return _TargetLine(target, self._meta(meta), tuple(spans))

    def configuration(self, meta: Meta, children: list[Any]) -> _TargetLine:
        vec, unit, options = children[0], children[1], children[2:]
        angles = tuple(self._quantity(_Qty(t, unit), "angle") for t in vec[0])
        values = self._options(options, angular=True)
        spans = [("target.angles", vec[1]), *self._option_spans(options)]
        return _TargetLine(m.ConfigurationTarget(angles, **values), self._meta(meta), tuple(spans))

    # ---- parts and the score --------------------------------------------------------

    def part(self, meta: Meta, children: list[Any]) -> m.Part:
        from .assemble import assemble_part

        index = self._parts
        self._parts += 1
        key_tok, level_tok, arm_tok, *items = children
        self.table.add(index, "part", self._span(key_tok))
        self.table.add(index, "key", self._span(key_tok))
        self.table.add(index, "level", self._span(level_tok))
        self.table.add(index, "arm", self._span(arm_tok))
        head = (self._string(key_tok), str(level_tok), str(arm_tok).split("-")[0])
        return assemble_part(self, index, head, items)

    def start(self, meta: Meta, children: list[Any]) -> m.Score | None:
        root, *parts = children
        return m.Score(cast(str, root), tuple(cast(list[m.Part], parts)))


def _acc_dim(angular: bool) -> Dimension:
    return "angle" if angular else "length"

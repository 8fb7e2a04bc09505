"""Builds the Score inside lark's parser callbacks, recording where everything stands.

The transformer is embedded in the LALR parser (no parse tree is built: that halves the
time of a large file), so one instance serves every parse; the state of the current parse
(its source name, diagnostics and spans) lives in a context variable. Nothing here raises
on user input: a wrong unit, a duplicate clause or a target before its track line becomes
a diagnostic and the part is still built, so one run reports them all.
"""

from __future__ import annotations

from typing import Any, cast

from lark import Token, Transformer

from . import model as m
from .assemble import assemble_part
from .locate import SCORE, WHOLE
from .reading import Clause, TargetLine, TokenReader, Where
from .units import Dimension


class ToScore(TokenReader, Transformer[Token, m.Score | None]):
    """The parser's callbacks, one per rule; ``state`` is the parse in progress."""

    # ---- clauses ------------------------------------------------------------------

    def score_head(self, children: list[Token]) -> str:
        self.state.table.add(SCORE, "root", self._span(children[0]))
        return self._string(children[0])

    def name(self, children: list[Token]) -> Clause:
        return Clause("name", self._string(children[1]), self._over(children[0], children[1]))

    def repeat(self, children: list[Token]) -> Clause:
        value = self._whole(str(children[1]), children[1], "repeat")
        return Clause("repeat", value, self._over(children[0], children[1]))

    def origin(self, children: list[Token]) -> Clause:
        return Clause("origin", self._origin(children[1]), self._over(children[0], children[1]))

    def estimate(self, children: list[Token]) -> Clause:
        start, duration = self._quantity(children[2], "time"), self._quantity(children[4], "time")
        return Clause("estimate", m.Estimate(start, duration), self._over(children[0], children[4]))

    def children(self, children: list[Token]) -> Clause:
        keys = tuple(self._string(t) for t in children[1:])
        spans = tuple(("children", i, self._span(t)) for i, t in enumerate(children[1:]))
        return Clause("children", keys, self._over(children[0], children[-1]), spans)

    def track(self, children: list[Token]) -> Clause:
        chain = cast(m.Chain, str(children[1]))
        spans = (("chain", WHOLE, self._span(children[1])),)
        value = (chain, len(children) > 2)
        return Clause("track", value, self._over(children[0], children[-1]), spans)

    # ---- triggers -----------------------------------------------------------------

    def start_clause(self, children: list[Any]) -> Clause:
        inner = cast(Clause, children[1])
        return Clause("start", inner.value, self._over(children[0], inner.span), inner.spans)

    def with_parent(self, children: list[Token]) -> Clause:
        return Clause("start", m.WithParent(), self._span(children[0]))

    def after_end(self, children: list[Token]) -> Clause:
        ref = ("start.ref", WHOLE, self._span(children[1]))
        value = m.AfterEnd(self._string(children[1]))
        return Clause("start", value, self._over(children[0], children[1]), (ref,))

    def after_start(self, children: list[Token]) -> Clause:
        spans = [("start.ref", WHOLE, self._span(children[1]))]
        delay = 0.0
        if len(children) > 2:
            delay = self._quantity(children[3], "time")
            spans.append(("start.delay", WHOLE, self._span(children[3])))
        value = m.AfterStart(self._string(children[1]), delay)
        return Clause("start", value, self._over(children[0], children[-1]), tuple(spans))

    def at_progress(self, children: list[Token]) -> Clause:
        spans = (
            ("start.ref", WHOLE, self._span(children[1])),
            ("start.fraction", WHOLE, self._span(children[2])),
        )
        value = m.AtProgress(self._string(children[1]), self._quantity(children[2], "fraction"))
        return Clause("start", value, self._over(children[0], children[2]), spans)

    def at_time(self, children: list[Token]) -> Clause:
        spans = (("start.seconds", WHOLE, self._span(children[1])),)
        value = m.AtTime(self._quantity(children[1], "time"))
        return Clause("start", value, self._over(children[0], children[1]), spans)

    # ---- targets ------------------------------------------------------------------

    def accuracy(self, children: list[Token]) -> Clause:
        return Clause("accuracy", children[1], self._over(children[0], children[1]))

    def window(self, children: list[Token]) -> Clause:
        return Clause("window", children[1], self._over(children[0], children[1]))

    def _options(self, options: list[Clause], angular: bool) -> dict[str, Any]:
        """accuracy, window and from, each at most once, converted to SI units."""
        found: dict[str, Clause] = {}
        for opt in options:
            if opt.aspect in found:
                word = "from" if opt.aspect == "origin" else opt.aspect
                self.report(f"'{word}' is given twice for this target", opt.span)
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
    ) -> TargetLine:
        options = [c for c in children if isinstance(c, Clause)]
        spans += [("target." + o.aspect, o.span) for o in options]
        last = options[-1].span if options else children[-1]
        return TargetLine(target, self._over(children[0], last), tuple(spans))

    def spatial(self, children: list[Any]) -> TargetLine:
        options = children[3:]
        position = self._vector(children[1], "a position", "length", children[2])
        values = self._options(options, angular=False)
        if "accuracy" not in values:
            span = self._over(children[0], children[-1] if not options else options[-1].span)
            self.report("a spatial target needs an accuracy (e.g. 'accuracy 0.02 m')", span)
            values["accuracy"] = 0.01
        target = m.SpatialTarget(position, **values)
        return self._line(children, target, [("target.position", self._span(children[1]))])

    def orientation(self, children: list[Any]) -> TargetLine:
        palm = self._vector(children[2], "a palm direction", None, None)
        metacarpus = self._vector(children[4], "a metacarpus direction", None, None)
        rest = children[5:]
        frame: m.Frame = "relative"
        if rest and isinstance(rest[0], Token):
            frame = cast(m.Frame, str(rest[0]))
        options = [c for c in rest if isinstance(c, Clause)]
        target = m.OrientationTarget(palm, metacarpus, frame, **self._options(options, True))
        spans = [
            ("target.palm", self._span(children[2])),
            ("target.metacarpus", self._span(children[4])),
        ]
        return self._line(children, target, spans)

    def configuration(self, children: list[Any]) -> TargetLine:
        vec, unit = children[1], children[2]
        angles = tuple(self._quantity(n, "angle", unit) for n in self._numbers(vec))
        target = m.ConfigurationTarget(angles, **self._options(children[3:], angular=True))
        return self._line(children, target, [("target.angles", self._span(vec))])

    # ---- parts and the score --------------------------------------------------------

    def part(self, children: list[Any]) -> m.Part:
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

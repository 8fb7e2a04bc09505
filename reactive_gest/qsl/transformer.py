"""Turns lark's parse tree into the typed AST, checking what is local to one node.

Nothing here raises: every problem becomes a diagnostic and the tree is still built, so
that one run reports as much as it can.
"""

from __future__ import annotations

from typing import Any, cast

from lark import Token, Transformer, v_args
from lark.tree import Meta

from . import ast, local_checks
from .diagnostics import Diagnostic

_Header = tuple[str, ast.Span]
_RULE_TYPES = (ast.Synchro1, ast.Synchro2, ast.SynchroAbs, ast.Repeat)


class _Directive:
    """An ident-body met in a header; kept apart from rules until the node is built."""

    __slots__ = ("arm", "span")

    def __init__(self, arm: ast.Arm, span: ast.Span) -> None:
        self.arm, self.span = arm, span


@v_args(meta=True)
class ToAst(Transformer[Token, list[ast.Description]]):
    """One instance per parse: it collects the diagnostics of that parse."""

    def __init__(self, source: str) -> None:
        super().__init__(visit_tokens=False)
        self.source = source
        self.diagnostics: list[Diagnostic] = []

    # ---- spans and numbers --------------------------------------------------------

    def _meta_span(self, meta: Meta) -> ast.Span:
        if getattr(meta, "empty", True):
            return ast.NO_SPAN
        return ast.Span(
            self.source,
            ast.Position(meta.line, meta.column),
            ast.Position(meta.end_line, meta.end_column),
        )

    def _tok_span(self, tok: Token) -> ast.Span:
        return ast.Span(
            self.source,
            ast.Position(tok.line or 1, tok.column or 1),
            ast.Position(tok.end_line or 1, tok.end_column or 1),
        )

    def _number(self, tok: Token) -> float:
        return local_checks.number(str(tok), self._tok_span(tok), self.diagnostics)

    def _whole(self, tok: Token, what: str) -> int:
        return local_checks.whole(str(tok), self._tok_span(tok), what, self.diagnostics)

    # ---- words --------------------------------------------------------------------

    def _id(self, children: list[Any]) -> _Header:
        toks = [c for c in children if isinstance(c, Token)]
        span = ast.Span(self.source, self._tok_span(toks[0]).start, self._tok_span(toks[-1]).end)
        if toks[0].type == "QUOTED":
            return local_checks.quoted_id(str(toks[0]), span, self.diagnostics), span
        return " ".join(str(t) for t in toks), span

    def _rule_id(self, tok: Token) -> str:
        return str(tok)[1:-1].strip() if tok.type == "QUOTED" else str(tok)

    def direction(self, tok: Token) -> ast.Direction:
        return local_checks.direction(str(tok), self._tok_span(tok), self.diagnostics)

    # ---- locations ----------------------------------------------------------------

    def space_point(self, meta: Meta, children: list[Token]) -> ast.SpacePoint:
        distance = cast(ast.Distance, str(children[1])) if len(children) > 1 else None
        return ast.SpacePoint(self.direction(children[0]), distance, self._meta_span(meta))

    def body_point(self, meta: Meta, children: list[Token]) -> ast.BodyPoint:
        direction = self.direction(children[2]) if len(children) > 2 else None
        return ast.BodyPoint(
            cast(ast.Proximity, str(children[0])),
            str(children[1]),
            direction,
            self._meta_span(meta),
        )

    def relative_point(self, meta: Meta, children: list[Token]) -> ast.RelativePoint:
        direction = self.direction(children[1]) if len(children) > 1 else None
        size = cast(ast.Size, str(children[2])) if len(children) > 2 else None
        return ast.RelativePoint(direction, size, self._meta_span(meta))

    # ---- movements ----------------------------------------------------------------

    def _movement(self, primitive: str, meta: Meta, children: list[Any]) -> ast.Movement:
        locations = tuple(c for c in children if not isinstance(c, Token))
        numbers = [c for c in children if isinstance(c, Token)]
        count = self._whole(numbers[0], f"the count of {primitive}") if numbers else None
        return ast.Movement(primitive, locations, count, self._meta_span(meta))

    def pointing(self, meta: Meta, children: list[Any]) -> ast.Movement:
        return self._movement("pointing", meta, children)

    bare_point = pointing

    def straight_line(self, meta: Meta, children: list[Any]) -> ast.Movement:
        return self._movement("straight-line", meta, children)

    def curve(self, meta: Meta, children: list[Any]) -> ast.Movement:
        return self._movement("curve", meta, children)

    def ellipse(self, meta: Meta, children: list[Any]) -> ast.Movement:
        return self._movement("ellipse", meta, children)

    def wave(self, meta: Meta, children: list[Any]) -> ast.Movement:
        return self._movement("wave", meta, children)

    def zigzag(self, meta: Meta, children: list[Any]) -> ast.Movement:
        return self._movement("zigzag", meta, children)

    def spiral(self, meta: Meta, children: list[Any]) -> ast.Movement:
        return self._movement("spiral", meta, children)

    # ---- hand ---------------------------------------------------------------------

    def modifier(self, meta: Meta, children: list[Token]) -> ast.Modifier:
        kind = local_checks.modifier_kind(str(children[0]))
        fingers = [(str(t), self._tok_span(t)) for t in children[1:]]
        names = local_checks.fingers_twice(kind, fingers, self.diagnostics)
        return ast.Modifier(kind, names, self._meta_span(meta))

    def configuration(self, meta: Meta, children: list[Any]) -> ast.Configuration:
        return ast.Configuration(str(children[0]), tuple(children[1:]), self._meta_span(meta))

    def orientation(self, meta: Meta, children: list[Token]) -> ast.Orientation:
        kind = cast(Any, str(children[2])) if len(children) > 2 else None
        palm, metacarpus = self.direction(children[0]), self.direction(children[1])
        return ast.Orientation(palm, metacarpus, kind, self._meta_span(meta))

    # ---- rules --------------------------------------------------------------------

    def _duration(self, number: Token, unit: Token) -> ast.Duration:
        return ast.Duration(self._number(number), cast(Any, str(unit)))

    def synchro1(self, meta: Meta, c: list[Token]) -> ast.Synchro1:
        ids = self._rule_id(c[1]), self._rule_id(c[2])
        return ast.Synchro1(self._number(c[0]), *ids, span=self._meta_span(meta))

    def synchro2(self, meta: Meta, c: list[Token]) -> ast.Synchro2:
        ids = self._rule_id(c[2]), self._rule_id(c[3])
        return ast.Synchro2(self._duration(c[0], c[1]), *ids, span=self._meta_span(meta))

    def synchro_abs(self, meta: Meta, c: list[Token]) -> ast.SynchroAbs:
        delay = self._duration(c[0], c[1])
        return ast.SynchroAbs(delay, self._rule_id(c[2]), self._meta_span(meta))

    def repeat(self, meta: Meta, c: list[Token]) -> ast.Repeat:
        ids = tuple(self._rule_id(t) for t in c[1:])
        return ast.Repeat(self._whole(c[0], "a repeat count"), ids, self._meta_span(meta))

    def arm(self, meta: Meta, c: list[Token]) -> _Directive:
        return _Directive(cast(ast.Arm, str(c[0])), self._tok_span(c[0]))

    # ---- hierarchy ----------------------------------------------------------------

    def header_id(self, meta: Meta, children: list[Token]) -> _Header:
        return self._id(children)

    def reference(self, meta: Meta, children: list[Any]) -> ast.Reference:
        arm = children[-1] if isinstance(children[-1], _Directive) else None
        name, _ = self._id(children[:-1] if arm else children)
        return ast.Reference(name, arm.arm if arm else None, self._meta_span(meta))

    def parent_typo(self, meta: Meta, children: list[Any]) -> Diagnostic:
        diag = local_checks.parent_typo(self._meta_span(meta))
        self.diagnostics.append(diag)
        return diag

    def _parts(self, level: str, children: list[Any]) -> dict[str, Any]:
        ids = [c for c in children if isinstance(c, tuple)]
        arms = [c for c in children if isinstance(c, _Directive)]
        rules = tuple(c for c in children if isinstance(c, _RULE_TYPES))
        body = tuple(
            c for c in children if not isinstance(c, (tuple, _Directive, Diagnostic, *_RULE_TYPES))
        )
        local_checks.extra_parts(level, ids, [a.span for a in arms], self.diagnostics)
        return {
            "id": ids[0][0] if ids else None,
            "arm": arms[0].arm if arms else None,
            "rules": rules,
            "body": body,
        }

    def _build(self, cls: type, level: str, meta: Meta, children: list[Any]) -> Any:
        p = self._parts(level, children)
        field = "items" if cls is ast.SeqGestem else "children"
        return cls(
            id=p["id"],
            arm=p["arm"],
            rules=p["rules"],
            span=self._meta_span(meta),
            **{field: p["body"]},
        )

    def seq_gestem(self, meta: Meta, children: list[Any]) -> ast.SeqGestem:
        return cast(ast.SeqGestem, self._build(ast.SeqGestem, "seq-gestem", meta, children))

    def elementary_gesture(self, meta: Meta, children: list[Any]) -> ast.ElementaryGesture:
        eg = self._build(ast.ElementaryGesture, "elementary gesture", meta, children)
        return cast(ast.ElementaryGesture, eg)

    def gesture(self, meta: Meta, children: list[Any]) -> ast.Gesture:
        return cast(ast.Gesture, self._build(ast.Gesture, "gesture", meta, children))

    def phrase(self, meta: Meta, children: list[Any]) -> ast.Phrase:
        return cast(ast.Phrase, self._build(ast.Phrase, "phrase", meta, children))

    def start(self, meta: Meta, children: list[Any]) -> list[ast.Description]:
        return list(children)

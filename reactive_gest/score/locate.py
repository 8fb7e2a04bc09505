"""Where each element of a Score stands, so that the validator can point at it.

A Score read from a .score file knows the line and column of every clause; one read from
JSON knows the JSON path of every field; one from the compiler knows only the QSL origins
of its parts and targets. The validator asks a :class:`Locator` and does not care which.

Places are named by the part's index in ``Score.parts``, an aspect (``"part"``,
``"start"``, ``"children"``, ``"target"``...) and an item index (a child, a target).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Final, Protocol

from ..qsl.ast import Position, Span
from .model import Origin, Score

#: The part index used for places that belong to the score as a whole (its root).
SCORE: Final = -1
#: The item index of places that are not one item of a list.
WHOLE: Final = -1

Place = tuple[int, str, int]


class Locator(Protocol):
    def locate(self, part: int, aspect: str, item: int = WHOLE) -> Span:
        """The span of one place; falls back to the nearest enclosing one."""
        ...


def _fallbacks(part: int, aspect: str, item: int) -> list[Place]:
    """``target.accuracy`` of target 3 -> that field, target 3, the track, the part."""
    out = [(part, aspect, item)]
    head = aspect.split(".", 1)[0]
    if head != aspect:
        out.append((part, head, item))
    if item != WHOLE:
        out.append((part, head, WHOLE))
    if head == "target":
        out.append((part, "track", WHOLE))
    out.append((part, "part", WHOLE))
    return out


class _Token(Protocol):
    line: int | None
    column: int | None
    end_line: int | None
    end_column: int | None


@dataclass
class SpanTable:
    """The places a parser recorded; ``source`` names the text they belong to.

    A place is kept as a Span or, cheaper to record, as its first and last tokens.
    """

    source: str
    spans: dict[Place, Span | tuple[_Token, _Token]] = field(default_factory=dict)

    def add(self, part: int, aspect: str, span: Span | tuple[Any, Any], item: int = WHOLE) -> None:
        self.spans.setdefault((part, aspect, item), span)

    def resolve(self, found: Span | tuple[_Token, _Token]) -> Span:
        if isinstance(found, Span):
            return found
        first, last = found
        start = Position(first.line or 1, first.column or 1)
        return Span(self.source, start, Position(last.end_line or 1, last.end_column or 1))

    def locate(self, part: int, aspect: str, item: int = WHOLE) -> Span:
        for place in _fallbacks(part, aspect, item):
            found = self.spans.get(place)
            if found is not None:
                return self.resolve(found)
        root = self.spans.get((SCORE, "root", WHOLE))
        return self.resolve(root) if root is not None else _start_of(self.source)


class OriginLocator:
    """Points at the QSL origins a Score carries (the compiler's output)."""

    def __init__(self, score: Score, source: str = "<score>") -> None:
        self.score = score
        self.source = source

    def locate(self, part: int, aspect: str, item: int = WHOLE) -> Span:
        if not 0 <= part < len(self.score.parts):
            return _start_of(self.source)
        p = self.score.parts[part]
        origin = p.origin
        track = p.track
        if aspect.startswith("target") and track is not None and 0 <= item < len(track.targets):
            origin = track.targets[item].origin or origin
        return origin_span(origin) if origin is not None else _start_of(self.source)


class JsonLocator:
    """Names places by their JSON path (``$.parts[3].track.targets[0].accuracy``)."""

    def locate(self, part: int, aspect: str, item: int = WHOLE) -> Span:
        return Span(json_path(part, aspect, item), Position(1, 1), Position(1, 1))


_JSON_FIELDS: Final[dict[str, str]] = {
    "part": "",
    "track": ".track",
    "chain": ".track.chain",
    "estimate": ".estimate",
    "repeat": ".repeat",
    "name": ".name",
    "level": ".level",
    "arm": ".arm",
    "key": ".key",
    "start": ".start",
    "start.ref": ".start.ref",
    "start.delay": ".start.delay",
    "start.fraction": ".start.fraction",
    "start.seconds": ".start.seconds",
    "origin": ".origin",
}


def json_path(part: int, aspect: str, item: int = WHOLE) -> str:
    if part == SCORE:
        return f"$.{aspect}"
    base = f"$.parts[{part}]"
    head, _, rest = aspect.partition(".")
    if head == "children":
        return base + ".children" + (f"[{item}]" if item != WHOLE else "")
    if head == "target":
        where = base + f".track.targets[{item}]"
        return where + (f".{rest}" if rest else "")
    return base + _JSON_FIELDS.get(aspect, "." + aspect)


def origin_span(origin: Origin) -> Span:
    start = Position(origin.line, origin.column)
    return Span(origin.path, start, Position(origin.line, origin.column + 1))


def _start_of(source: str) -> Span:
    return Span(source, Position(1, 1), Position(1, 2))

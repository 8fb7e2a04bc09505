"""The structural checks a Score needs before the controller may run it.

The same checks serve a hand-written .score file (placed by line and column), a JSON
score (placed by JSON path) and the compiler's output (placed at the QSL origins).
``validate_score`` never raises: it returns every problem it finds.
"""

from __future__ import annotations

from collections.abc import Iterator

from ..qsl.diagnostics import Diagnostic, error
from . import model as m
from .limits import MAX_DELAY, MAX_PARTS, MAX_REPEAT, MAX_TARGETS
from .locate import SCORE, Locator, OriginLocator
from .printer import quote
from .triggers import check_triggers
from .validate_values import check_strings, check_track, finite, is_number

_RANK = {level: n for n, level in enumerate(m.LEVELS)}


def validate_score(score: m.Score, locate: Locator | None = None) -> list[Diagnostic]:
    """Every structural problem of ``score``; an empty list means the controller can run it."""
    at = locate if locate is not None else OriginLocator(score)
    if len(score.parts) > MAX_PARTS:
        message = f"the score has {len(score.parts)} parts (limit {MAX_PARTS})"
        return [error(message, at.locate(SCORE, "root"))]
    targets = sum(len(p.track.targets) for p in score.parts if isinstance(p.track, m.Track))
    if targets > MAX_TARGETS:
        message = f"the score has {targets} targets (limit {MAX_TARGETS})"
        return [error(message, at.locate(SCORE, "root"))]
    out: list[Diagnostic] = []
    for i, part in enumerate(score.parts):
        out += check_strings(part, i, at)
        out += _check_part(part, i, at)
        out += check_track(part, i, at)
    tree = list(_check_tree(score, at))
    out += tree
    if not tree:
        out += check_triggers(score, at)
    return out


def _check_part(part: m.Part, i: int, at: Locator) -> Iterator[Diagnostic]:
    name = quote(part.key) if isinstance(part.key, str) else repr(part.key)
    if part.level not in m.LEVELS:
        yield error(f"part {name}: unknown level {part.level!r}", at.locate(i, "level"))
    if part.arm not in ("left", "right"):
        yield error(f"part {name}: unknown arm {part.arm!r}", at.locate(i, "arm"))
    leaf = part.level == "seq-gestem"
    if leaf and part.children:
        yield error(f"part {name}: a seq-gestem has no children", at.locate(i, "children"))
    if leaf and part.track is None:
        yield error(f"part {name}: a seq-gestem needs a track", at.locate(i, "part"))
    if not leaf and part.level in m.LEVELS and part.track is not None:
        yield error(f"part {name}: only a seq-gestem has a track", at.locate(i, "track"))
    if not leaf and part.level in m.LEVELS and not part.children:
        yield error(f"part {name}: a {part.level} needs children", at.locate(i, "part"))
    if not isinstance(part.repeat, int) or isinstance(part.repeat, bool):
        yield error(f"part {name}: repeat must be a whole number", at.locate(i, "repeat"))
    elif not 1 <= part.repeat <= MAX_REPEAT:
        yield error(
            f"part {name}: repeat must be 1 to {MAX_REPEAT}, found {part.repeat}",
            at.locate(i, "repeat"),
        )
    for value, what in ((part.estimate.start, "start"), (part.estimate.duration, "duration")):
        if not finite(value) or not value >= 0:
            yield error(
                f"part {name}: estimated {what} must be a finite time >= 0, found {value}",
                at.locate(i, "estimate"),
            )
    yield from _check_timing_values(part, name, i, at)


def _check_timing_values(part: m.Part, name: str, i: int, at: Locator) -> Iterator[Diagnostic]:
    start = part.start
    if isinstance(start, m.AfterStart):
        if not is_number(start.delay) or not 0 <= start.delay <= MAX_DELAY:
            yield error(
                f"part {name}: delay must be 0 to {MAX_DELAY:g} s, found {start.delay}",
                at.locate(i, "start.delay"),
            )
    elif isinstance(start, m.AtProgress):
        if not is_number(start.fraction) or not 0 <= start.fraction <= 1:
            yield error(
                f"part {name}: progress must be 0 to 100 %, found {start.fraction * 100:g} %",
                at.locate(i, "start.fraction"),
            )
    elif isinstance(start, m.AtTime):
        if not is_number(start.seconds) or not 0 <= start.seconds <= MAX_DELAY:
            yield error(
                f"part {name}: start time must be 0 to {MAX_DELAY:g} s, found {start.seconds}",
                at.locate(i, "start.seconds"),
            )
    elif not isinstance(start, m.AfterEnd | m.WithParent):
        yield error(f"part {name}: unknown trigger {start!r}", at.locate(i, "start"))


def _check_tree(score: m.Score, at: Locator) -> Iterator[Diagnostic]:
    """Unique keys, the root, children that exist, one parent each, parents listed first."""
    index: dict[str, int] = {}
    for i, part in enumerate(score.parts):
        if part.key in index:
            yield error(
                f"part key {quote(part.key)} is used twice",
                at.locate(i, "key"),
                related=(("first used", at.locate(index[part.key], "key")),),
            )
        else:
            index[part.key] = i
    if score.root not in index:
        yield error(f"the root {quote(score.root)} is not a part", at.locate(SCORE, "root"))
        return
    parent: dict[str, int] = {}
    for i, part in enumerate(score.parts):
        for c, child in enumerate(part.children):
            where = at.locate(i, "children", c)
            if child not in index:
                yield error(f"part {quote(part.key)}: no part {quote(child)}", where)
            elif child == score.root:
                yield error(f"the root {quote(child)} cannot be a child", where)
            elif parent.get(child) == i:
                yield error(f"part {quote(part.key)} lists {quote(child)} twice", where)
            elif child in parent:
                first = score.parts[parent[child]].key
                yield error(
                    f"part {quote(child)} is a child of both {quote(first)} and {quote(part.key)}",
                    where,
                )
            else:
                parent[child] = i
                yield from _check_pair(score, i, index[child], c, at)
    for i, part in enumerate(score.parts):
        if part.key != score.root and part.key not in parent and index.get(part.key) == i:
            yield error(
                f"part {quote(part.key)} has no parent (only the root {quote(score.root)} may)",
                at.locate(i, "part"),
            )


def _check_pair(score: m.Score, i: int, j: int, c: int, at: Locator) -> Iterator[Diagnostic]:
    parent, child = score.parts[i], score.parts[j]
    where = at.locate(i, "children", c)
    if j < i:
        yield error(
            f"part {quote(child.key)} is listed before its parent {quote(parent.key)}", where
        )
    elif _RANK.get(child.level, 0) < _RANK.get(parent.level, 0):
        yield error(
            f"a {parent.level} cannot hold the {child.level} {quote(child.key)}",
            where,
        )

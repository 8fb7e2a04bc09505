"""The numeric checks of a Score: its tracks and targets, its timing values, its strings.

Each check returns diagnostics placed through a Locator; nothing here raises, whatever
a hand-built or decoded Score holds (wrong types included).
"""

from __future__ import annotations

import math
import unicodedata
from collections.abc import Callable, Iterator
from functools import lru_cache
from typing import Any

from ..qsl.ast import Span
from ..qsl.diagnostics import Diagnostic, error
from . import model as m
from .limits import MAX_KEY_CHARS, MAX_LINE, MAX_PATH_CHARS, MIN_NORM, MIN_SINE
from .locate import WHOLE, Locator
from .printer import quote

_KIND_OF_TARGET = {"arm": "spatial", "wrist": "orientation", "hand": "configuration"}
_BAD_CATEGORIES = frozenset({"Cc", "Cs", "Zl", "Zp"})


def is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def finite(value: Any) -> bool:
    return is_number(value) and math.isfinite(value)


def text_problem(text: Any, limit: int) -> str | None:
    """Why a key, name or path cannot be written in a .score line, if it cannot."""
    if not isinstance(text, str):
        return f"must be text, not {type(text).__name__}"
    return _str_problem(text, limit)


@lru_cache(maxsize=4096)
def _str_problem(text: str, limit: int) -> str | None:
    """Cached: the same origin path recurs on every target of a compiled score."""
    if len(text) > limit:
        return f"has {len(text)} characters (limit {limit})"
    for ch in text:
        if unicodedata.category(ch) in _BAD_CATEGORIES:
            return f"holds the control character U+{ord(ch):04X}"
    return None


def check_strings(part: m.Part, i: int, at: Locator) -> Iterator[Diagnostic]:
    name = quote(part.key) if isinstance(part.key, str) else repr(part.key)
    problem = text_problem(part.key, MAX_KEY_CHARS)
    if problem or part.key == "":
        yield error(f"part key {name} {problem or 'is empty'}", at.locate(i, "key"))
    if part.name is not None:
        problem = text_problem(part.name, MAX_KEY_CHARS)
        if problem:
            yield error(f"part {name}: its name {problem}", at.locate(i, "name"))
    yield from check_origin(part.origin, f"part {name}", lambda: at.locate(i, "origin"))


def check_origin(origin: Any, owner: str, where: Callable[[], Span]) -> Iterator[Diagnostic]:
    """``where`` is called only when there is something to report (locating costs)."""
    if origin is None:
        return
    if not isinstance(origin, m.Origin):
        yield error(f"{owner}: its origin is not an Origin", where())
        return
    problem = text_problem(origin.path, MAX_PATH_CHARS)
    if problem:
        yield error(f"{owner}: its origin's path {problem}", where())
    for value, what in ((origin.line, "line"), (origin.column, "column")):
        if not isinstance(value, int) or isinstance(value, bool) or not 1 <= value <= MAX_LINE:
            yield error(f"{owner}: origin {what} must be 1 to {MAX_LINE}, found {value}", where())


def check_track(part: m.Part, i: int, at: Locator) -> Iterator[Diagnostic]:
    track = part.track
    if track is None:
        return
    name = quote(part.key)
    if track.chain not in m.CHAINS:
        yield error(f"part {name}: unknown chain {track.chain!r}", at.locate(i, "chain"))
        return
    side, kind = track.chain.split("-")
    if side != part.arm:
        yield error(
            f"part {name} is on the {part.arm} arm but its track drives {track.chain}",
            at.locate(i, "chain"),
        )
    if not track.targets:
        yield error(f"part {name}: its track has no targets", at.locate(i, "track"))
    for t, target in enumerate(track.targets):
        owner = f"part {name}, target {t + 1}"
        if m.TARGET_KIND.get(type(target)) != kind:
            yield error(
                f"{owner}: a {kind} track takes {_KIND_OF_TARGET[kind]} targets, "
                f"not {type(target).__name__}",
                at.locate(i, "target", t),
            )
            continue
        yield from check_target(target, owner, lambda a, t=t: at.locate(i, a, t))


def check_target(target: m.Target, owner: str, where: Any) -> Iterator[Diagnostic]:
    if not finite(target.accuracy) or not target.accuracy > 0:
        yield error(
            f"{owner}: accuracy must be a number above 0, found {target.accuracy}",
            where("target.accuracy"),
        )
    if not finite(target.window) or not target.window >= 0:
        yield error(
            f"{owner}: window must be a finite number >= 0, found {target.window}",
            where("target.window"),
        )
    yield from check_origin(target.origin, owner, lambda: where("target"))
    if isinstance(target, m.SpatialTarget):
        yield from _vector(target.position, f"{owner}: position", where("target.position"))
    elif isinstance(target, m.ConfigurationTarget):
        yield from _angles(target.angles, owner, where("target.angles"))
    else:
        yield from _directions(target, owner, where)


def _vector(values: Any, what: str, where: Any) -> Iterator[Diagnostic]:
    if not isinstance(values, tuple) or len(values) != 3:
        yield error(f"{what} must be 3 numbers (x, y, z)", where)
    elif not all(finite(v) for v in values):
        yield error(f"{what} holds a number that is not finite", where)


def _angles(angles: Any, owner: str, where: Any) -> Iterator[Diagnostic]:
    if not isinstance(angles, tuple) or len(angles) != m.HAND_ANGLES:
        count = len(angles) if isinstance(angles, tuple) else "no"
        yield error(
            f"{owner}: a configuration takes {m.HAND_ANGLES} angles "
            f"(5 fingers x 4 joints), found {count}",
            where,
        )
    elif not all(finite(a) for a in angles):
        yield error(f"{owner}: an angle is not a finite number", where)


def _directions(target: m.OrientationTarget, owner: str, where: Any) -> Iterator[Diagnostic]:
    norms = []
    for value, what in ((target.palm, "palm"), (target.metacarpus, "metacarpus")):
        problems = list(_vector(value, f"{owner}: {what}", where(f"target.{what}")))
        yield from problems
        norm = math.hypot(*value) if not problems else 0.0
        if not problems and not (MIN_NORM <= norm < math.inf):
            yield error(
                f"{owner}: the {what} direction cannot be normalised", where(f"target.{what}")
            )
            norm = 0.0
        norms.append(norm)
    if target.frame not in ("relative", "absolute"):
        yield error(f"{owner}: frame must be relative or absolute", where("target"))
    if 0.0 in norms:
        return
    p = [c / norms[0] for c in target.palm]
    q = [c / norms[1] for c in target.metacarpus]
    cross = (p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0])
    if math.hypot(*cross) < MIN_SINE:
        yield error(
            f"{owner}: palm and metacarpus are parallel; they must set a hand frame",
            where("target.metacarpus"),
        )


__all__ = ["WHOLE", "check_strings", "check_track", "finite", "is_number", "quote"]

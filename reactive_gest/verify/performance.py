"""A performance as `verify` reads it: the motion, the Score it played, and the QSL items
each target came from.

A target's *hold* is the stretch of frames from the moment its chain reports it reached
to the chain's next report (at most `MAX_HOLD`): what the QSL asks of the target is
measured there, at its best frame.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..avatar import Avatar, Side
from ..avatar.body import hand_point_names, hand_surface
from ..motion import Motion, MotionEvent
from ..qsl import ast
from ..score.model import Origin, Score

Arr = NDArray[np.float64]
#: The longest hold measured after a target is reached (s).
MAX_HOLD = 0.5
ItemAt = tuple[str, int, int]


def walk(node: object) -> Iterator[object]:
    """Every value of an AST (tuples and dataclasses, spans left out), depth first."""
    yield node
    if isinstance(node, tuple):
        for x in node:
            yield from walk(x)
    elif dataclasses.is_dataclass(node) and not isinstance(node, type):
        for f in dataclasses.fields(node):
            if f.name != "span":
                yield from walk(getattr(node, f.name))


def items_by_place(documents: object) -> dict[ItemAt, ast.Item]:
    """Every movement, hand shape and orientation of the documents, by where it starts."""
    out: dict[ItemAt, ast.Item] = {}
    for node in walk(documents):
        if isinstance(node, ast.Movement | ast.Configuration | ast.Orientation):
            s = node.span
            out[(s.source, s.start.line, s.start.column)] = node
    return out


@dataclass(frozen=True)
class Reached:
    """One report that a target was reached: the frames of its hold."""

    index: int
    t: float
    first: int  # frame index where the hold starts
    stop: int  # one past its last frame
    out_of_reach: bool = False  # reported out of reach: the chain went as near as it could


class Performance:
    """The motion of one Score with the items its targets came from."""

    def __init__(self, motion: Motion, score: Score, items: dict[ItemAt, ast.Item]) -> None:
        self.motion, self.score, self.items = motion, score, items
        self._names = {name: i for i, name in enumerate(motion.point_names)}
        self._by_chain: dict[str, list[MotionEvent]] = {}
        for e in motion.events:
            if e.kind in ("reached", "unreachable") and e.chain is not None:
                self._by_chain.setdefault(e.chain, []).append(e)

    def point(self, name: str) -> Arr:
        """Positions (N, 3) of frame `name` over the performance."""
        return self.motion.points[:, self._names[name]]

    def hand(self, side: Side, avatar: Avatar) -> Arr:
        """The solid points (N, H, 3) of one hand over the performance: the palm's two
        faces, the finger joints and tips (`avatar.body.hand_surface`)."""
        frames = np.stack([self.point(n) for n in hand_point_names(side)], axis=1)
        normal = self.motion.palm_normal[:, 0 if side == "left" else 1]
        half = float(avatar.boxes[f"{side}_palm"][2]) / 2.0
        return hand_surface(frames, normal, half)

    def item(self, origin: Origin | None) -> ast.Item | None:
        if origin is None:
            return None
        return self.items.get((origin.path, origin.line, origin.column))

    def frame_at(self, t: float) -> int:
        i = int(np.searchsorted(self.motion.t, t - 1e-9))
        return min(i, len(self.motion.t) - 1)

    def reached(self, key: str, chain: str, index: int) -> list[Reached]:
        """The holds of target `index` of part `key` on `chain` (one per run), from its
        report, reached or out of reach (the chain then holds the nearest it could); empty
        when it was never reported."""
        events = self._by_chain.get(chain, [])
        out = []
        for k, e in enumerate(events):
            if e.key != key or e.index != index:
                continue
            until = events[k + 1].t if k + 1 < len(events) else self.motion.t[-1]
            end = min(until, e.t + MAX_HOLD)
            first = self.frame_at(e.t)
            stop = max(self.frame_at(end), first + 1)
            out.append(Reached(index, e.t, first, stop, e.kind == "unreachable"))
        return out

    def previous_report(self, chain: str, t: float) -> float:
        """When `chain` last reported a target before time t (0 if never)."""
        before = [e.t for e in self._by_chain.get(chain, []) if e.t < t - 1e-9]
        return before[-1] if before else 0.0

    def times(self, kind: str) -> dict[str, float]:
        """The first `started` or `ended` time of each part, by key."""
        out: dict[str, float] = {}
        for e in self.motion.events:
            if e.kind == kind and e.key is not None:
                out.setdefault(e.key, e.t)
        return out

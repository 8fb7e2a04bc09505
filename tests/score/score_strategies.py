"""Hypothesis strategies for random valid Scores: any tree of levels, tracks that fit their
chains, triggers that never wait on themselves, and floats of every kind (tiny, huge,
negative zero), keys and paths with quotes, backslashes, `#` and non-ASCII text.
"""

from __future__ import annotations

import math
from typing import Any

from hypothesis import strategies as st

from reactive_gest.score import model as m

_text_chars = st.characters(blacklist_categories=("Cc", "Cs", "Zl", "Zp"))
texts = st.text(_text_chars, max_size=12) | st.sampled_from(['"', "\\", "#", "a b", "é/ü"])
keys = st.text(_text_chars, min_size=1, max_size=12)
finite = st.floats(allow_nan=False, allow_infinity=False)
non_negative = st.floats(min_value=0.0, allow_infinity=False)
positive = st.floats(min_value=0.0, exclude_min=True, allow_infinity=False)
origins = st.none() | st.builds(
    m.Origin, texts, st.integers(1, 2**31 - 1), st.integers(1, 2**31 - 1)
)


def _sine(a: m.Vec3, b: m.Vec3) -> float:
    na, nb = math.hypot(*a), math.hypot(*b)
    cx = a[1] * b[2] - a[2] * b[1]
    cy = a[2] * b[0] - a[0] * b[2]
    cz = a[0] * b[1] - a[1] * b[0]
    return math.hypot(cx, cy, cz) / (na * nb)


_directions = st.tuples(*[st.floats(-100, 100)] * 3).filter(lambda v: math.hypot(*v) > 1e-3)
_frames = st.tuples(_directions, _directions).filter(lambda pq: _sine(*pq) > 0.05)


@st.composite
def spatial_targets(draw: st.DrawFn) -> m.SpatialTarget:
    position = draw(st.tuples(finite, finite, finite))
    return m.SpatialTarget(position, draw(positive), draw(non_negative), draw(origins))


@st.composite
def orientation_targets(draw: st.DrawFn) -> m.OrientationTarget:
    palm, metacarpus = draw(_frames)
    frame = draw(st.sampled_from(["relative", "absolute"]))
    return m.OrientationTarget(
        palm, metacarpus, frame, draw(positive), draw(non_negative), draw(origins)
    )


@st.composite
def configuration_targets(draw: st.DrawFn) -> m.ConfigurationTarget:
    angles = tuple(draw(st.lists(finite, min_size=20, max_size=20)))
    return m.ConfigurationTarget(angles, draw(positive), draw(non_negative), draw(origins))


_TARGETS: dict[str, Any] = {
    "arm": spatial_targets(),
    "wrist": orientation_targets(),
    "hand": configuration_targets(),
}


@st.composite
def tracks(draw: st.DrawFn, side: m.Side) -> m.Track:
    kind = draw(st.sampled_from(["arm", "wrist", "hand"]))
    targets = tuple(draw(st.lists(_TARGETS[kind], min_size=1, max_size=3)))
    chain: Any = f"{side}-{kind}"
    return m.Track(chain, targets, draw(st.booleans()))


@st.composite
def _shape(draw: st.DrawFn, max_parts: int) -> list[tuple[m.Level, int | None]]:
    """(level, parent index) in pre-order: parents first, levels never rising."""
    nodes: list[tuple[m.Level, int | None]] = []

    def grow(level: m.Level, parent: int | None, depth: int) -> None:
        me = len(nodes)
        nodes.append((level, parent))
        if level == "seq-gestem":
            return
        for _ in range(draw(st.integers(1, 3))):
            rank = m.LEVELS.index(level)
            leaf = len(nodes) >= max_parts or depth >= 3
            child = "seq-gestem" if leaf else draw(st.sampled_from(m.LEVELS[rank:]))
            grow(child, me, depth + 1)

    grow(draw(st.sampled_from(m.LEVELS)), None, 0)
    return nodes


def _ancestors(i: int, nodes: list[tuple[m.Level, int | None]]) -> set[int]:
    out = set()
    parent = nodes[i][1]
    while parent is not None:
        out.add(parent)
        parent = nodes[parent][1]
    return out


@st.composite
def _trigger(draw: st.DrawFn, earlier: list[str]) -> m.Trigger:
    """Refs only to parts earlier in pre-order and not ancestors: never a cycle."""
    choices = [st.just(m.WithParent()), st.builds(m.AtTime, st.floats(0, 3600))]
    if earlier:
        ref = st.sampled_from(earlier)
        choices += [
            st.builds(m.AfterEnd, ref),
            st.builds(m.AfterStart, ref, st.floats(0, 3600)),
            st.builds(m.AtProgress, ref, st.floats(0, 1)),
        ]
    return draw(st.one_of(choices))


@st.composite
def scores(draw: st.DrawFn, max_parts: int = 10) -> m.Score:
    nodes = draw(_shape(max_parts))
    names = draw(st.lists(keys, min_size=len(nodes), max_size=len(nodes), unique=True))
    parts = []
    for i, (level, _) in enumerate(nodes):
        side = draw(st.sampled_from(["left", "right"]))
        banned = _ancestors(i, nodes)
        earlier = [names[j] for j in range(i) if j not in banned]
        children = tuple(names[j] for j, (_, p) in enumerate(nodes) if p == i)
        parts.append(
            m.Part(
                key=names[i],
                level=level,
                arm=side,
                start=draw(_trigger(earlier)),
                children=children,
                track=draw(tracks(side)) if level == "seq-gestem" else None,
                repeat=draw(st.integers(1, 100)),
                name=draw(st.none() | texts),
                estimate=m.Estimate(draw(st.floats(0, 1e9)), draw(st.floats(0, 1e9))),
                origin=draw(origins),
            )
        )
    return m.Score(names[0], tuple(parts))

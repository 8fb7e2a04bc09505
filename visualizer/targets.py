"""The spatial targets a motion went through, and when each was the current one.

The motion file keeps the Score it performed (its `score` text) and the events: a
part's `started`, then a `reached` or `unreachable` per target of its track (`key`,
`index`). Target i of a hand's track is current from the part's start, or from target
i-1's event, until its own event; that interval is when the renderer draws it.
"""

from __future__ import annotations

from reactive_gest.score.model import SpatialTarget
from reactive_gest.score.parser import ScoreError, parse_score

from ..motion import Motion
from .frames import TargetSphere

MAX_TARGETS = 10_000


def spatial_tracks(motion: Motion) -> dict[str, tuple[SpatialTarget, ...]]:
    """Per part key, the spatial targets of its arm track (empty without a valid score)."""
    if not motion.score.strip():
        return {}
    try:
        score = parse_score(motion.score, f"{motion.source}:score")
    except ScoreError:
        return {}
    out: dict[str, tuple[SpatialTarget, ...]] = {}
    for part in score.parts:
        if part.track is None or not part.track.chain.endswith("-arm"):
            continue
        spatial = tuple(t for t in part.track.targets if isinstance(t, SpatialTarget))
        if spatial and len(spatial) == len(part.track.targets):
            out[part.key] = spatial
    return out


def motion_targets(motion: Motion) -> list[TargetSphere]:
    """Each spatial target as a sphere of its accuracy, over the time it was current."""
    tracks = spatial_tracks(motion)
    since: dict[str, float] = {}
    taken: dict[str, int] = {}  # targets of the current run of each part that have had an event
    out: list[TargetSphere] = []
    end = float(motion.t[-1])
    for e in motion.events:  # in the order they happened: times may tie or differ by rounding
        key = e.key or e.id
        if key not in tracks:
            continue
        if e.kind == "started":
            since[key], taken[key] = e.t, 0
        elif e.kind in ("reached", "unreachable") and e.index is not None and key in since:
            if 0 <= e.index < len(tracks[key]):
                out.append(_sphere(tracks[key][e.index], since[key], e.t))
            since[key], taken[key] = e.t, taken[key] + 1
        elif e.kind == "ended":
            since.pop(key, None)
        if len(out) >= MAX_TARGETS:
            break
    for key, start in since.items():  # still running at the end: its next target
        if taken[key] < len(tracks[key]):
            out.append(_sphere(tracks[key][taken[key]], start, end))
    return out


def _sphere(target: SpatialTarget, start: float, end: float) -> TargetSphere:
    return TargetSphere(target.position, max(target.accuracy, 1e-3), start, end)

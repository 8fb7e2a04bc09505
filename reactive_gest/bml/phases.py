"""A compiled QSL description seen as a BML gesture: its preparation, stroke and
retraction, and which of its parts' events are its sync points (docs/bml.md, "Sync
points").

The stroke is found by the first rule that applies:

1. **marked**: a part whose id is ``stroke`` (any case) is the stroke phase;
2. **sequence**: the description's second top-level item, when it follows the first,
   is the stroke (the first is the preparation);
3. **split**: the first movement of the arm (its track's first target) is the
   preparation, the rest of that track the stroke (the track is cut in two parts);
4. **posture**: the description is one posture (a single place): the preparation
   reaches it, and ready, strokeStart, stroke and strokeEnd are when it is reached.

The stroke part is started by the block's clock (`AtTime`), so its start lands on its
scheduled time and a wait before it is a pre-stroke hold; the retraction (the rest
tracks of `compiler.rest`) is a part of its own, started when the gesture relaxes.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from ..compiler.estimate import ChainState, TimedTarget, target_times, timeline
from ..compiler.models import Geometry, TimingModel
from ..motion import MotionEvent
from ..score.model import (
    AfterEnd,
    Chain,
    OrientationTarget,
    Part,
    Score,
    Side,
    SpatialTarget,
    Track,
    Vec3,
)

STROKE_NAME = "stroke"


@dataclass(frozen=True)
class SyncEvent:
    """What happens at a sync point: a part's ``started`` or ``ended``, or a target of a
    chain ``reached`` (``index``) in a leaf."""

    kind: str
    key: str
    chain: str | None = None
    index: int | None = None


@dataclass(frozen=True)
class GesturePhases:
    """One compiled description as a gesture: its parts (keys as given), the stroke part
    to start on the clock, the lengths of its phases (s) and its sync points' events."""

    parts: tuple[Part, ...]
    root: str
    rule: str
    stroke_key: str | None
    #: start -> ready (the preparation), strokeStart -> stroke, strokeStart -> strokeEnd
    preparation: float
    to_stroke: float
    stroke: float
    #: the arms the description moves, and how long each takes back to rest from where
    #: the description leaves it
    retraction: dict[Side, float]
    events: dict[str, SyncEvent]
    #: what each chain holds last, for the retraction's estimate
    final: ChainState
    #: the arm's first target (chain, place, accuracy) and when it is reached from rest
    approach: tuple[str, Vec3, float, float] | None = None

    def preparation_from(self, where: ChainState, timing: TimingModel) -> float:
        """The preparation when the arm starts where ``where`` holds it (the end of the
        arm's previous gesture) instead of at rest."""
        if self.approach is None or self.approach[0] not in where:
            return self.preparation
        chain, place, accuracy, from_rest = self.approach
        side: Side = "left" if chain.startswith("left") else "right"
        start = where[chain]
        took = timing.movement_time(side, (start[0], start[1], start[2]), place, accuracy)
        return max(0.0, self.preparation - from_rest + took)


@dataclass(frozen=True)
class Models:
    """What the phases are measured with: the compiler's timing and geometry, and the
    tracks that take each chain back to rest."""

    timing: TimingModel
    geometry: Geometry
    rest: dict[Chain, Track]


def phases_of(score: Score, models: Models) -> GesturePhases:
    """The phases of a description's Score (as the compiler gives it, root at 0 s)."""
    timing, geometry = models.timing, models.geometry
    parts = {p.key: p for p in score.parts}
    root = parts[score.root]
    marked = next((p for p in score.parts if (p.name or "").casefold() == STROKE_NAME), None)
    if marked is not None and marked.key != root.key:
        return _with_stroke_part(score, marked, "marked", models)
    if len(root.children) >= 2:
        second = parts[root.children[1]]
        if isinstance(second.start, AfterEnd) and second.start.ref == root.children[0]:
            return _with_stroke_part(score, second, "sequence", models)
    runs = timeline(parts, {k: p.estimate for k, p in parts.items()}, timing, geometry)
    first_arm = next((r for r in runs if r.chain.endswith("-arm")), None)
    if first_arm is not None:
        leaf = parts[first_arm.key]
        assert leaf.track is not None
        if len(leaf.track.targets) >= 2 and leaf.repeat == 1 and leaf.key != root.key:
            return _split(score, leaf, runs, models)
    end = root.estimate.duration
    posture = SyncEvent("ended", root.key)
    return GesturePhases(
        score.parts,
        root.key,
        "posture",
        None,
        end,
        0.0,
        0.0,
        _retraction(runs, models),
        dict.fromkeys(("ready", "strokeStart", "stroke", "strokeEnd"), posture),
        _final(runs),
        _approach(runs),
    )


def _with_stroke_part(score: Score, stroke: Part, rule: str, models: Models) -> GesturePhases:
    parts = {p.key: p for p in score.parts}
    estimates = {k: p.estimate for k, p in parts.items()}
    runs = timeline(parts, estimates, models.timing, models.geometry)
    inside = _subtree(parts, stroke.key)
    arm_runs = [r for r in runs if r.key in inside and r.chain.endswith("-arm")]
    begin = stroke.estimate.start
    to_stroke = arm_runs[0].end - begin if arm_runs else stroke.estimate.duration
    first = arm_runs[0] if arm_runs else None
    hit = (
        SyncEvent("reached", first.key, first.chain, first.index)
        if first is not None
        else SyncEvent("ended", stroke.key)
    )
    ready = (
        SyncEvent("ended", stroke.start.ref)
        if isinstance(stroke.start, AfterEnd)
        else SyncEvent("started", stroke.key)
    )
    return GesturePhases(
        score.parts,
        score.root,
        rule,
        stroke.key,
        begin,
        max(0.0, to_stroke),
        stroke.estimate.duration,
        _retraction(runs, models),
        {
            "ready": ready,
            "strokeStart": SyncEvent("started", stroke.key),
            "stroke": hit,
            "strokeEnd": SyncEvent("ended", stroke.key),
        },
        _final(runs),
        _approach(runs),
    )


def _split(score: Score, leaf: Part, runs: list[TimedTarget], models: Models) -> GesturePhases:
    """The first arm leaf cut after its first target: the preparation keeps the leaf's
    trigger, the stroke (the rest of the track, under the leaf's own key, so that what
    waits for the leaf still waits for the whole movement) starts on the clock."""
    assert leaf.track is not None
    mine = [r for r in runs if r.key == leaf.key]
    prep_key = f"{leaf.key}/preparation"
    first, second = mine[0], mine[1]
    prep = replace(
        leaf,
        key=prep_key,
        name=None,
        track=Track(leaf.track.chain, leaf.track.targets[:1], leaf.track.coarticulated),
        estimate=replace(leaf.estimate, duration=round(first.end - first.start, 3)),
    )
    rest = replace(
        leaf,
        start=AfterEnd(prep_key),
        track=Track(leaf.track.chain, leaf.track.targets[1:], leaf.track.coarticulated),
        estimate=replace(
            leaf.estimate,
            start=round(first.end, 3),
            duration=round(max(0.0, leaf.estimate.start + leaf.estimate.duration - first.end), 3),
        ),
    )
    out: list[Part] = []
    for part in score.parts:
        if part.key == leaf.key:
            out += [prep, rest]
        elif leaf.key in part.children:
            i = part.children.index(leaf.key)
            children = (*part.children[:i], prep_key, *part.children[i:])
            out.append(replace(part, children=children))
        else:
            out.append(part)
    root = next(p for p in score.parts if p.key == score.root)
    return GesturePhases(
        tuple(out),
        score.root,
        "split",
        leaf.key,
        first.end,
        second.end - second.start,
        max(0.0, root.estimate.duration - first.end),
        _retraction(runs, models),
        {
            "ready": SyncEvent("ended", prep_key),
            "strokeStart": SyncEvent("started", leaf.key),
            "stroke": SyncEvent("reached", leaf.key, leaf.track.chain, 0),
            "strokeEnd": SyncEvent("ended", score.root),
        },
        _final(runs),
        _approach(runs),
    )


def measured(phases: GesturePhases, events: list[MotionEvent], whole: str) -> GesturePhases:
    """The phases as the description, performed alone from rest and followed by its
    retraction (the part ``whole`` holding both), took them: the preparation, the stroke
    and the way back to rest, where its events say; the estimates elsewhere."""

    def when(mark: SyncEvent) -> float | None:
        for e in events:
            same = e.kind == mark.kind and e.key == mark.key
            if same and (mark.index is None or (e.chain, e.index) == (mark.chain, mark.index)):
                return e.t
        return None

    start = when(SyncEvent("started", phases.root))
    ready, begin = when(phases.events["ready"]), when(phases.events["strokeStart"])
    hit, end = when(phases.events["stroke"]), when(phases.events["strokeEnd"])
    finished = when(SyncEvent("ended", phases.root))
    rest = when(SyncEvent("ended", whole))
    if None in (start, ready, begin, hit, end, finished):
        return phases
    assert start is not None and ready is not None and begin is not None
    assert hit is not None and end is not None and finished is not None
    back = dict(phases.retraction)
    if rest is not None:
        back = dict.fromkeys(back, rest - finished)
    return replace(
        phases,
        preparation=ready - start,
        to_stroke=hit - begin,
        stroke=end - begin,
        retraction=back,
    )


def _approach(runs: list[TimedTarget]) -> tuple[str, Vec3, float, float] | None:
    first = next((r for r in runs if r.chain.endswith("-arm")), None)
    if first is None or not isinstance(first.target, SpatialTarget):
        return None
    return (first.chain, first.target.position, first.target.accuracy, first.end)


def _subtree(parts: dict[str, Part], key: str) -> set[str]:
    out, stack = set(), [key]
    while stack:
        k = stack.pop()
        out.add(k)
        stack += parts[k].children
    return out


def _final(runs: list[TimedTarget]) -> ChainState:
    """Where each chain is left: its last target's values, as the estimates keep them."""
    state: ChainState = {}
    for run in sorted(runs, key=lambda r: r.end):
        target = run.target
        if isinstance(target, SpatialTarget):
            state[run.chain] = target.position
        elif isinstance(target, OrientationTarget):
            state[run.chain] = (*target.palm, *target.metacarpus)
        else:
            state[run.chain] = target.angles
    return state


def _retraction(runs: list[TimedTarget], models: Models) -> dict[Side, float]:
    """How long each arm the description moves takes back to rest (its slowest chain)."""
    final = _final(runs)
    out: dict[Side, float] = {}
    for chain in final:
        side: Side = "left" if chain.startswith("left") else "right"
        track = models.rest[chain]  # type: ignore[index]
        took = sum(target_times(track, dict(final), models.timing, models.geometry))
        out[side] = max(out.get(side, 0.0), took)
    return out


def chains_of(parts: tuple[Part, ...]) -> set[Chain]:
    return {p.track.chain for p in parts if p.track is not None}

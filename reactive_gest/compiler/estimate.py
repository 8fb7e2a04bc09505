"""Expected start and duration of every part, from the motion model's own timing fit.

A leaf's duration is the sum of its targets' movement times, each from where the chain
was before (the rest posture at first). Chains are followed in the order the parts are
expected to start, which depends on the durations, so the two are computed twice: the
second pass uses the start order of the first. A part starts when its parent has started
and its trigger has fired; it ends when all its children have ended, `repeat` times over.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from ..score.model import (
    AfterEnd,
    AfterStart,
    AtProgress,
    AtTime,
    Estimate,
    OrientationTarget,
    Side,
    SpatialTarget,
    Target,
    Track,
    Vec3,
)
from .assemble import Node
from .models import Geometry, TimingModel

ChainState = dict[str, tuple[float, ...]]


def estimate(
    nodes: Mapping[str, Node], root: str, timing: TimingModel, geometry: Geometry
) -> dict[str, Estimate]:
    leaves = [k for k, n in nodes.items() if n.track is not None]
    durations = _held_with_the_arm(nodes, _leaf_durations(nodes, leaves, timing, geometry))
    times = _Times(nodes, root, durations).all()
    leaves.sort(key=lambda k: times[k].start)
    durations = _held_with_the_arm(nodes, _leaf_durations(nodes, leaves, timing, geometry))
    return _Times(nodes, root, durations).all()


def _held_with_the_arm(nodes: Mapping[str, Node], durations: dict[str, float]) -> dict[str, float]:
    """An absolute orientation is held in the body frame while the arm moves: the wrist
    settles into it only as the arm does, so it lasts at least as long as the movement
    seq-gestems of its elementary gesture."""
    out = dict(durations)
    for key, node in nodes.items():
        track = node.track
        if track is None or node.parent is None or not track.chain.endswith("wrist"):
            continue
        if not any(
            isinstance(t, OrientationTarget) and t.frame == "absolute" for t in track.targets
        ):
            continue
        for sibling in nodes[node.parent].children:
            other = nodes[sibling].track
            if other is not None and other.chain.endswith("arm") and sibling in durations:
                out[key] = max(out[key], durations[sibling])
    return out


def _leaf_durations(
    nodes: Mapping[str, Node], order: list[str], timing: TimingModel, geometry: Geometry
) -> dict[str, float]:
    state: ChainState = {}
    out = {}
    for key in order:
        node = nodes[key]
        assert node.track is not None
        total = 0.0
        for _ in range(node.repeat):
            total += _track_time(node.track, state, timing, geometry)
        out[key] = total
    return out


def _track_time(track: Track, state: ChainState, timing: TimingModel, geo: Geometry) -> float:
    return sum(target_times(track, state, timing, geo))


def target_times(
    track: Track, state: ChainState, timing: TimingModel, geo: Geometry
) -> list[float]:
    """How long each target of the track takes, from where the chain was (`state`, which
    is updated to where the track leaves it)."""
    side: Side = "left" if track.chain.startswith("left") else "right"
    out: list[float] = []
    for target in track.targets:
        if isinstance(target, SpatialTarget):
            before = state.get(track.chain) or geo.rest_hand_position(side)
            if target.window > 0:
                out.append(timing.via_time(_distance(before, target.position), target.accuracy))
            else:
                start = (before[0], before[1], before[2])
                out.append(timing.movement_time(side, start, target.position, target.accuracy))
            state[track.chain] = target.position
        elif isinstance(target, OrientationTarget):
            held = state.get(track.chain)
            if held is None:
                palm, metacarpus = geo.rest_orientation(side)
                held = (*palm, *metacarpus)
            out.append(timing.orientation_time(_turn(held, target), target.accuracy))
            state[track.chain] = (*target.palm, *target.metacarpus)
        else:
            old = np.asarray(state.get(track.chain) or geo.rest_hand())
            change = float(np.max(np.abs(np.asarray(target.angles) - old)))
            out.append(timing.configuration_time(change, target.accuracy))
            state[track.chain] = target.angles
    return out


@dataclass(frozen=True)
class TimedTarget:
    """One run of a target on the expected timeline: when the chain takes it, when it
    gets there."""

    chain: str
    key: str
    index: int
    start: float
    end: float
    target: Target


def latest(runs: list[TimedTarget], chain: str, before: float) -> TimedTarget | None:
    """The last run of a target of `chain` begun before `before` (runs in start order)."""
    found = None
    for run in runs:
        if run.start >= before:
            break
        if run.chain == chain:
            found = run
    return found


class HasTrack(Protocol):
    """A part of the timing tree as `timeline` reads it: a compiler node or a Score part."""

    @property
    def track(self) -> Track | None: ...

    @property
    def repeat(self) -> int: ...


def timeline(
    nodes: Mapping[str, HasTrack],
    times: Mapping[str, Estimate],
    timing: TimingModel,
    geometry: Geometry,
) -> list[TimedTarget]:
    """Every target run of every leaf at its expected time, in the order they start."""
    leaves = sorted(
        (k for k, n in nodes.items() if n.track is not None), key=lambda k: times[k].start
    )
    state: ChainState = {}
    out: list[TimedTarget] = []
    for key in leaves:
        track = nodes[key].track
        assert track is not None
        t = times[key].start
        for _ in range(nodes[key].repeat):
            for index, took in enumerate(target_times(track, state, timing, geometry)):
                out.append(TimedTarget(track.chain, key, index, t, t + took, track.targets[index]))
                t += took
    out.sort(key=lambda x: x.start)
    return out


def _distance(a: tuple[float, ...], b: Vec3) -> float:
    return math.dist(a, b)


def _frame(palm: tuple[float, ...], metacarpus: tuple[float, ...]) -> np.ndarray:
    """The hand frame (columns metacarpus, palm x metacarpus, palm), orthonormalised."""
    z = np.asarray(palm, dtype=np.float64)
    z = z / np.linalg.norm(z)
    x = np.asarray(metacarpus, dtype=np.float64)
    x = x - z * float(x @ z)
    x = x / np.linalg.norm(x)
    return np.stack([x, np.cross(z, x), z], axis=1)


def _turn(before: tuple[float, ...], target: OrientationTarget) -> float:
    """The angle of the rotation from one hand frame to the other (rad)."""
    r = _frame(before[:3], before[3:]).T @ _frame(target.palm, target.metacarpus)
    return math.acos(max(-1.0, min(1.0, (float(np.trace(r)) - 1.0) / 2.0)))


class _Times:
    """Start and end of every part by the triggers, memoised; the checks rule out loops."""

    def __init__(self, nodes: Mapping[str, Node], root: str, leaves: Mapping[str, float]):
        self.nodes, self.root, self.leaves = nodes, root, leaves
        self.starts: dict[str, float] = {}
        self.ends: dict[str, float] = {}
        self.busy: set[str] = set()

    def all(self) -> dict[str, Estimate]:
        out = {}
        for key in self.nodes:
            start = self.start(key)
            out[key] = Estimate(start, self.end(key) - start)
        return out

    def start(self, key: str) -> float:
        if key in self.starts:
            return self.starts[key]
        self._enter(key)
        node = self.nodes[key]
        parent = self.start(node.parent) if node.parent is not None else 0.0
        trigger = node.start
        if isinstance(trigger, AfterEnd):
            fired = self.end(trigger.ref)
        elif isinstance(trigger, AfterStart):
            fired = self.start(trigger.ref) + trigger.delay
        elif isinstance(trigger, AtProgress):
            ref_start = self.start(trigger.ref)
            fired = ref_start + trigger.fraction * (self.end(trigger.ref) - ref_start)
        elif isinstance(trigger, AtTime):
            fired = trigger.seconds
        else:
            fired = parent
        self.busy.discard(key)
        self.starts[key] = max(parent, fired)
        return self.starts[key]

    def end(self, key: str) -> float:
        if key in self.ends:
            return self.ends[key]
        start = self.start(key)
        self._enter(key)
        node = self.nodes[key]
        if node.track is not None:
            length = self.leaves[key]
        else:
            once = max((self.end(c) for c in node.children), default=start) - start
            length = once * node.repeat
        self.busy.discard(key)
        self.ends[key] = start + length
        return self.ends[key]

    def _enter(self, key: str) -> None:
        if key in self.busy:
            raise ValueError(f"the start of part '{key}' depends on itself")
        self.busy.add(key)

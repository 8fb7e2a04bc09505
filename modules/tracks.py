"""A Score track on the wire and in the control loops: the three forms of one thing.

The RTC sends a leaf's `Track` as one `TargetTrack` message; the SMS task turns it into
the control loops' own target types and takes it one segment at a time (a run of targets
that flow into each other, ending at one the chain settles on).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..control.targets import ConfigurationTarget as LoopConfiguration
from ..control.targets import OrientationTarget as LoopOrientation
from ..control.targets import PositionTarget
from ..protocols.messages import SystemEvent, TargetTrack
from ..score.model import (
    OrientationTarget,
    Score,
    SpatialTarget,
    Target,
    Track,
)

LoopTarget = PositionTarget | LoopOrientation | LoopConfiguration

#: The key of the tracks that take the chains back to rest. The last target of such a
#: track is reported `reached` once the chain is still there (`REST_STILL`), so that the
#: RTC's `rest` event means the avatar is at rest, not entering its rest posture.
REST_KEY = "rest"
#: Joint speed (rad/s) under which a chain is still, for the end of a rest track.
REST_STILL = 1e-3
_KIND = {"arm": "position", "wrist": "orientation", "hand": "configuration"}
_WIDTH = {"position": 3, "orientation": 6, "configuration": 20}


def chain_kind(chain: str) -> str:
    """`arm`, `wrist` or `hand` for a chain name such as `right-wrist`."""
    return chain.partition("-")[2]


def module_chains(module: str) -> frozenset[str]:
    """The chains a module drives: an arm task its arm and wrist, a hand task its hand."""
    side, _, part = module.partition("-")
    if side not in ("left", "right"):
        return frozenset()
    if part == "arm":
        return frozenset({module, f"{side}-wrist"})
    return frozenset({module}) if part == "hand" else frozenset()


#: System news that takes a module's chains out of play (until it joins again).
LOSSES = ("module-died", "module-failed", "module-stopped")


def note_availability(news: SystemEvent, lost: dict[str, str]) -> frozenset[str]:
    """Update ``lost`` (chain -> why it cannot move) from a module's news; the chains the
    news took out of play (none when it brought them back or concerns none)."""
    chains = module_chains(news.module)
    if news.kind == "module-joined":
        for chain in chains:
            lost.pop(chain, None)
    elif news.kind in LOSSES and chains:
        lost.update(dict.fromkeys(chains, f"module {news.module} {news.kind[len('module-') :]}"))
        return chains
    return frozenset()


def score_chains(score: Score) -> frozenset[str]:
    """The chains a Score's tracks move."""
    return frozenset(p.track.chain for p in score.parts if p.track is not None)


def _row(target: Target) -> tuple[float, ...]:
    if isinstance(target, SpatialTarget):
        return target.position
    if isinstance(target, OrientationTarget):
        return (*target.palm, *target.metacarpus)
    return target.angles


def track_message(track: Track, key: str, t: float, request_id: int = 0) -> TargetTrack:
    """The wire form of a leaf's track."""
    kind = _KIND[chain_kind(track.chain)]
    width = _WIDTH[kind]
    values = np.array([_row(x) for x in track.targets], dtype=np.float64).reshape(-1, width)
    frames = [x.frame for x in track.targets if isinstance(x, OrientationTarget)]
    return TargetTrack(
        chain=track.chain,
        kind=kind,  # type: ignore[arg-type]
        values=values,
        accuracy=[x.accuracy for x in track.targets],
        window=[x.window for x in track.targets],
        frame=frames,
        coarticulated=track.coarticulated,
        key=key,
        request_id=request_id,
        t=t,
    )


def loop_targets(msg: TargetTrack) -> list[LoopTarget]:
    """The control loops' targets for a track message (their checks apply here)."""
    rows = np.asarray(msg.values, dtype=np.float64)
    n = len(msg.accuracy)
    takes = _KIND.get(chain_kind(msg.chain))
    if msg.kind != takes:
        raise ValueError(f"a {msg.kind} track for {msg.chain}, which takes {takes} targets")
    width = _WIDTH[msg.kind]
    if rows.shape != (n, width) or len(msg.window) != n or len(msg.frame) not in (0, n):
        raise ValueError(
            f"track for {msg.chain}: values of shape {rows.shape} for {n} targets of "
            f"{width} numbers, {len(msg.window)} windows, {len(msg.frame)} frames"
        )
    if not (np.isfinite(rows).all() and np.isfinite([*msg.accuracy, *msg.window]).all()):
        raise ValueError(f"track for {msg.chain}: values must be finite numbers")
    out: list[LoopTarget] = []
    for i, row in enumerate(rows):
        acc, win = msg.accuracy[i], msg.window[i]
        v = tuple(float(x) for x in row)
        if msg.kind == "position":
            out.append(PositionTarget((v[0], v[1], v[2]), acc, win))
        elif msg.kind == "orientation":
            frame = msg.frame[i] if i < len(msg.frame) else "relative"
            out.append(LoopOrientation((v[0], v[1], v[2]), (v[3], v[4], v[5]), frame, acc, win))
        else:
            out.append(LoopConfiguration(v, acc, win))
    return out


def segments(windows: Sequence[float]) -> list[tuple[int, int]]:
    """[start, stop) runs: each ends at a target with no coarticulation window."""
    out, begin = [], 0
    for i, window in enumerate(windows):
        if window <= 0.0 or i == len(windows) - 1:
            out.append((begin, i + 1))
            begin = i + 1
    return out

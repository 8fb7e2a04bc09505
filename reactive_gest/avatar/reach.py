"""Reachability as a query: position inverse kinematics of one arm within its limits.

Damped least squares from a handful of starting postures; a joint at a limit that the
step pushes further is frozen for that step (so the search slides along the limits).
The best point found is the nearest reachable one, reported whether or not the target
itself is reached: an unreachable query is an answer, never an exception.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .arm import ArmChain
from .errors import AvatarError

Arr = NDArray[np.float64]
REACH_TOLERANCE = 1e-3  # m: a target within this distance of the palm centre is reached
_ITERATIONS = 80
_DAMPING = 0.02  # m, keeps steps sane near singular (stretched) postures
_D = math.radians
#: Starting postures (chain order); the rest posture is tried first.
_SEEDS = (
    (_D(60), _D(10), _D(30), _D(90), 0.0, 0.0, 0.0),
    (_D(90), _D(-5), _D(60), _D(60), 0.0, 0.0, 0.0),
    (_D(30), _D(60), _D(0), _D(30), 0.0, 0.0, 0.0),
    (_D(120), _D(20), _D(40), _D(120), 0.0, 0.0, 0.0),
    (_D(20), _D(0), _D(80), _D(130), 0.0, 0.0, 0.0),
    (_D(140), _D(60), _D(-40), _D(20), 0.0, 0.0, 0.0),
)


@dataclass(frozen=True)
class ReachResult:
    """The arm posture that brings the palm centre nearest the target."""

    q: Arr
    nearest: Arr
    distance: float
    reachable: bool


def _descend(arm: ArmChain, q: Arr, target: Arr) -> tuple[Arr, Arr, float]:
    lo, hi = arm.lower, arm.upper
    position = arm.fk(q).position
    for _ in range(_ITERATIONS):
        pose, jp, _ = arm.kinematics(q)
        position = pose.position
        err = target - position
        if float(err @ err) < 1e-12:
            break
        free = np.ones(7, dtype=bool)
        step = np.zeros(7)
        for _ in range(7):
            j = jp[:, free]
            step = np.zeros(7)
            step[free] = j.T @ np.linalg.solve(j @ j.T + _DAMPING**2 * np.eye(3), err)
            blocked = free & (((q <= lo + 1e-12) & (step < 0)) | ((q >= hi - 1e-12) & (step > 0)))
            if not blocked.any():
                break
            free &= ~blocked
            if not free.any():
                break
        scale = min(1.0, 0.5 / max(1e-12, float(np.max(np.abs(step)))))  # at most ~30 deg
        q = np.clip(q + scale * step, lo, hi)
        if float(np.max(np.abs(scale * step))) < 1e-10:
            break
    position = arm.fk(q).position
    return q, position, float(np.linalg.norm(target - position))


def reach(arm: ArmChain, target: Arr, start: Arr | None = None) -> ReachResult:
    """Search the arm's joint space for the palm centre at ``target`` (world, m)."""
    target = np.asarray(target, dtype=np.float64)
    if target.shape != (3,) or not np.all(np.isfinite(target)):
        raise AvatarError(f"target {target!r} is not a finite 3-vector")
    seeds = [arm.rest if start is None else arm.clip(np.asarray(start, dtype=np.float64))]
    seeds += [arm.clip(np.array(s)) for s in _SEEDS]
    best: tuple[Arr, Arr, float] | None = None
    for seed in seeds:
        found = _descend(arm, seed.copy(), target)
        if best is None or found[2] < best[2]:
            best = found
        if best[2] < REACH_TOLERANCE * 1e-3:
            break
    assert best is not None
    q, nearest, distance = best
    return ReachResult(q, nearest, distance, distance < REACH_TOLERANCE)

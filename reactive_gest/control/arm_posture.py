"""The arm posture that puts the palm centre on a goal: the joint goal of a discrete move.

A point-to-point movement of the arm is driven in joint space, towards the posture found
here (docs/motion-model.md, "Discrete movements"): the arm's own task-space step (C, the
damped solve and the pull towards a comfortable posture in the task's null space, as in
`arm_command`) iterated as damped Gauss-Newton from that comfortable posture. Starting
from the same posture every time, a goal always gets the same joint goal, whatever the
arm did before; the pull settles the redundant swivel of the elbow there.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Sequence

from .arm_command import ArmInputs, arm_command
from .bell import Bell
from .chain import KinematicsFloats
from .params import ArmParams

_STILL = (0.0, 0.0, 0.0, 0.0)
#: The share of the gap to the comfortable posture (in the task's null space) that one
#: iteration closes, and the iterations of a full solve (0.25^30: under 1e-18 of it left).
_PULL = 0.75
FULL_SOLVE = 30
#: A solve stops early once the palm is this close to the goal (m) and the posture moves
#: less than this (rad) per iteration.
_TOLERANCE = 1e-7
#: Within this of a limit (rad), the pull also draws the joint away from it, this many
#: times harder.
_LIMIT_ROOM = 0.15
_AWAY = 4.0
#: The joint-limit margin of the solve (rad).
_SOLVE_MARGIN = 0.01
#: Bisections of the point where a joint-space line enters a target's sphere (2^-12 of
#: the line: well under a millimetre of the palm).
_ENTRY_STEPS = 12
#: Where a joint-space line is sampled for its palm path.
_PATH_SAMPLES = (0.0, 0.25, 0.5, 0.75, 1.0)


def _away(comfortable: float, q: float, lower: float, upper: float) -> float:
    """Where the null-space pull draws a joint: its comfortable angle, moved away from a
    limit the joint is within `_LIMIT_ROOM` of (a posture by a stop is no comfort)."""
    low = _LIMIT_ROOM - (q - lower)
    high = _LIMIT_ROOM - (upper - q)
    if low > 0.0:
        return comfortable + _AWAY * low
    if high > 0.0:
        return comfortable - _AWAY * high
    return comfortable


class PostureSolver:
    """Joint goals (the arm's joints 0-3) for palm goals, with the wrist's angles given."""

    def __init__(
        self,
        kinematics: KinematicsFloats,
        params: ArmParams,
        bell: Bell,
        lower: list[float],
        upper: list[float],
    ) -> None:
        self._kinematics = kinematics
        # C acts only on a joint about to pass its limit: the loop's wider margin would
        # also weaken the pull towards the comfortable posture near a limit, and leave the
        # solution parked by it; the pull closes `_PULL` of its gap per iteration (the
        # solution is the same at any rate, the loop's own would need 60 iterations)
        self._p = dataclasses.replace(
            params, limit_margin=_SOLVE_MARGIN, posture_gain=_PULL * params.loop.track_gain
        )
        self._bell = bell
        self._lower, self._upper = lower, upper
        #: one iteration moves the posture by the joint velocity for the task's tracking
        #: command over 1 / gain seconds: a full Gauss-Newton step on the palm's error
        self._h = 1.0 / params.loop.track_gain

    def solve(
        self,
        goal: Sequence[float],
        wrist: Sequence[float],
        comfortable: Sequence[float],
        iterations: int = FULL_SOLVE,
        start: Sequence[float] | None = None,
    ) -> list[float]:
        """The posture within the joint limits that puts the palm on `goal` (or as near as
        the arm gets), nearest `comfortable` in the task's null space; from `start` (by
        default `comfortable`) for `iterations` damped Gauss-Newton steps."""
        lower, upper, h = self._lower, self._upper, self._h
        q = [
            min(max(v, lo), hi)
            for v, lo, hi in zip(start or comfortable, lower, upper, strict=True)
        ]
        wrist = list(wrist)
        for _ in range(iterations):
            x, _, jp, _ = self._kinematics(q + wrist)
            pull = [
                _away(c, v, lo, hi)
                for c, v, lo, hi in zip(comfortable, q, lower, upper, strict=True)
            ]
            inputs = ArmInputs(x, goal, goal, jp, q, _STILL, pull, None, False)
            qd, _ = arm_command(inputs, None, self._bell, self._p, lower, upper)
            moved = 0.0
            for k in range(4):
                step = h * qd[k]
                new = min(max(q[k] + step, lower[k]), upper[k])
                moved = max(moved, abs(new - q[k]))
                q[k] = new
            if moved < _TOLERANCE and math.dist(x, goal) < _TOLERANCE:
                break
        return q

    def path(
        self, start: Sequence[float], target: Sequence[float], wrist: Sequence[float]
    ) -> tuple[float, float, float]:
        """Along the straight line in joint space from `start` to `target`: the palm's path
        length (m), the largest palm speed per unit of the line's parameter, |J (target -
        start)| (m), sampled at the quarters (where a bell is fastest), and that speed at
        the target (how the palm's distance maps to the joints' as the movement ends)."""
        gap = [b - a for a, b in zip(start, target, strict=True)]
        wrist = list(wrist)
        points, lever, end = [], 0.0, 0.0
        for s in _PATH_SAMPLES:
            posture = [a + s * g for a, g in zip(start, gap, strict=True)]
            x, _, jp, _ = self._kinematics(posture + wrist)
            points.append(x)
            end = math.sqrt(sum(sum(r[k] * gap[k] for k in range(4)) ** 2 for r in jp))
            if 0.0 < s < 1.0:
                lever = max(lever, end)
        length = sum(math.dist(a, b) for a, b in itertools.pairwise(points))
        return length, lever, end

    def movement_time(
        self,
        start: Sequence[float],
        target: Sequence[float],
        wrist: Sequence[float],
        distance: float,
        accuracy: float,
    ) -> tuple[float, float]:
        """The time scale (s) of a joint-space movement from posture `start` to `target`
        whose palm is planned to cover `distance` into a sphere of radius `accuracy`, and
        the palm's speed per unit of the line's parameter at the target (`path`).

        The longest of: the bell's own time scale for the palm's straight distance, Fitts'
        law on the palm's path (longer than the straight line), and the time that keeps
        the palm's speed at the bell's peak (1.875 times its mean) within
        `max_hand_speed`."""
        length, lever, end = self.path(start, target, wrist)
        bell = self._bell
        fitts = bell.time_scale(max(length, distance), accuracy)
        planned = bell.time_scale(distance, accuracy)
        return max(fitts, planned, 1.875 * lever / self._p.max_hand_speed), end

    def entry(
        self,
        start: Sequence[float],
        target: Sequence[float],
        wrist: Sequence[float],
        goal: Sequence[float],
        accuracy: float,
    ) -> float:
        """Where, along the straight line in joint space from `start` to `target` (0 to 1),
        the palm comes within `accuracy` of `goal`: 0 if it is there already, 1 if only
        the line's end gets there or nowhere does (a goal out of reach)."""
        wrist = list(wrist)

        def outside(s: float) -> bool:
            posture = [a + s * (b - a) for a, b in zip(start, target, strict=True)]
            return math.dist(self._kinematics(posture + wrist)[0], goal) > accuracy

        if not outside(0.0):
            return 0.0
        if outside(1.0):
            return 1.0
        lo, hi = 0.0, 1.0  # outside at lo, inside at hi
        for _ in range(_ENTRY_STEPS):
            mid = 0.5 * (lo + hi)
            if outside(mid):
                lo = mid
            else:
                hi = mid
        return hi

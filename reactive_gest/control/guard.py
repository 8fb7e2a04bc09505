"""The body is solid for the hand: the arm's sensory feedback against the torso and head.

The compiler keeps the hand out of the body where it settles (`compiler/clearance.py`);
on the way between targets the arm's joint-space line can still carry a finger through
the head or the torso. So the arm loop feels the body (the paper's sensory feedback, as
a constraint on the command): each step, the hand's solid points (the palm's faces, the
finger joints and tips) are placed where the arm's velocity carries them a filter's lag
later, and the `POINTS` deepest towards the body each give a velocity damper. Along the
body's outward normal there, a point may approach no faster than `GAIN` times its
distance from the skin, and a point inside moves out at `GAIN` times its depth. Where
the arm's command would break that, the missing normal speed is added through the
point's own Jacobian on the arm's four joints (a damped solve that leaves out a joint
on its limit); the rest of the command is left as it was. A hand away from the body
costs one distance test.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

import numpy as np
import numpy.typing as npt

from .limits import solve_damped3

Vec3 = tuple[float, float, float]
Array = npt.NDArray[np.float64]
Rows = Sequence[Sequence[float]]
#: The damper's gain (1/s): the approach slows to a stop over about 1 / GAIN seconds
#: (several times the filter's lag, 2 / omega, so that the lag does not carry the point
#: in).
GAIN = 15.0
#: How far a touch presses into the skin (m): the damper stops a point this deep, so
#: that a contact planned to touch is made.
PRESS = 0.001
#: How far outside the skin (m) the damper starts to watch a point.
WATCH = 0.05
#: How many of the hand's points (the deepest, where the arm carries them) the damper
#: holds each step, one after the other: a hand against the body touches it with more than
#: one, on more than one face.
POINTS = 3
#: The damping of the solve (m/s scale), as the arm loop's own.
_DAMPING = 0.05


class SolidLike(Protocol):
    """The solid body the hand feels (`avatar.body.Body`)."""

    def depths(self, points: Array) -> Array:
        """How deep points (K, 3) are inside (m; negative outside)."""
        ...

    def clear_of(self, p: Sequence[float]) -> float:
        """A lower bound of one point's distance from the body (m)."""
        ...

    def way_out(self, p: Sequence[float]) -> tuple[float, float, float]:
        """The outward direction that takes one point out fastest."""
        ...


class HandShape(Protocol):
    """The hand's solid points in the hand frame as the fingers are now."""

    @property
    def reach(self) -> float:
        """How far from the palm centre any point of the hand can be (m)."""
        ...

    def points(self) -> Array:
        """The points (K, 3)."""
        ...


def guarded(
    command: list[float],
    body: SolidLike,
    hand: HandShape,
    x: Sequence[float],
    rotation: Rows,
    jp: Rows,
    jw: Rows,
    q: Sequence[float],
    v: Sequence[float],
    lower: Sequence[float],
    upper: Sequence[float],
    lead: float,
) -> list[float]:
    """The arm's joint velocity command (4) with the damper applied: x the palm centre,
    `rotation` the hand frame's rows, jp and jw the position and angular Jacobians' rows
    (their first 4 columns read), q and v the arm's joints 0-3 and their velocities, their
    limits, and the loop's `lead` (s): the point's depth is taken where its velocity now
    carries it that much later, as the filter follows a new command only so fast."""
    if body.clear_of(x) > hand.reach + WATCH:
        return command
    # each point where the arm's velocity carries it `lead` later: the palm moving at
    # jp v, the hand turning at jw v about it; in one product, (R + lead W R) p for the
    # points p in the hand frame, W the turn's cross-product matrix
    v0, v1, v2, v3 = v[0], v[1], v[2], v[3]
    s0, s1, s2 = (r[0] * v0 + r[1] * v1 + r[2] * v2 + r[3] * v3 for r in jp)
    w0, w1, w2 = (r[0] * v0 + r[1] * v1 + r[2] * v2 + r[3] * v3 for r in jw)
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = rotation
    turn = [
        [
            r00 + lead * (w1 * r20 - w2 * r10),
            r01 + lead * (w1 * r21 - w2 * r11),
            r02 + lead * (w1 * r22 - w2 * r12),
        ],
        [
            r10 + lead * (w2 * r00 - w0 * r20),
            r11 + lead * (w2 * r01 - w0 * r21),
            r12 + lead * (w2 * r02 - w0 * r22),
        ],
        [
            r20 + lead * (w0 * r10 - w1 * r00),
            r21 + lead * (w0 * r11 - w1 * r01),
            r22 + lead * (w0 * r12 - w1 * r02),
        ],
    ]
    points = hand.points()
    shift = (x[0] + lead * s0, x[1] + lead * s1, x[2] + lead * s2)
    ahead = points @ np.array(turn).T + shift
    depths = body.depths(ahead)
    near = [i for i in np.argsort(-depths)[:POINTS].tolist() if depths[i] >= -WATCH]
    for i in near:
        a, b, c = points[i].tolist()
        lever = (
            r00 * a + r01 * b + r02 * c,
            r10 * a + r11 * b + r12 * c,
            r20 * a + r21 * b + r22 * c,
        )
        normal = body.way_out(ahead[i].tolist())
        command = _damped(command, float(depths[i]), normal, lever, jp, jw, q, lower, upper)
    return command


def _damped(
    command: list[float],
    depth: float,
    normal: Sequence[float],
    lever: Sequence[float],
    jp: Rows,
    jw: Rows,
    q: Sequence[float],
    lower: Sequence[float],
    upper: Sequence[float],
) -> list[float]:
    """The command with one point's damper applied: the point `depth` deep (m, negative
    outside) where its way out is `normal`, `lever` from the palm centre."""
    n0, n1, n2 = normal
    l0, l1, l2 = lever
    # the point's speed along the normal per joint: n . (jp_k + jw_k x lever), that is
    # n . jp_k + (lever x n) . jw_k
    m0, m1, m2 = l1 * n2 - l2 * n1, l2 * n0 - l0 * n2, l0 * n1 - l1 * n0
    (p0, p1, p2), (w0, w1, w2) = jp, jw
    along = 0.0
    for k, c in enumerate(command):
        if (q[k] <= lower[k] and c < 0.0) or (q[k] >= upper[k] and c > 0.0):
            continue  # a joint on its limit does not move past it
        along += (n0 * p0[k] + n1 * p1[k] + n2 * p2[k] + m0 * w0[k] + m1 * w1[k] + m2 * w2[k]) * c
    need = GAIN * (depth - PRESS)  # the least normal speed: an approach the distance allows
    if along >= need:
        return command
    # the point's velocity per joint: the palm's plus the hand's turn about it
    j = [
        [
            jp[i][k]
            + jw[(i + 1) % 3][k] * lever[(i + 2) % 3]
            - jw[(i + 2) % 3][k] * lever[(i + 1) % 3]
            for k in range(4)
        ]
        for i in range(3)
    ]
    lack = need - along
    # the missing normal speed from the joints that can give it: a joint on its limit
    # that the correction would push further is left out and the rest solved again
    free = [True] * 4
    delta = [0.0] * 4
    for _ in range(4):
        rows = [[row[k] if free[k] else 0.0 for k in range(4)] for row in j]
        delta = _solve(rows, lack, normal)
        blocked = [
            k
            for k in range(4)
            if free[k]
            and ((q[k] <= lower[k] and delta[k] < 0.0) or (q[k] >= upper[k] and delta[k] > 0.0))
        ]
        if not blocked:
            break
        for k in blocked:
            free[k] = False
    return [c + d for c, d in zip(command, delta, strict=True)]


def _solve(rows: list[list[float]], lack: float, normal: Sequence[float]) -> list[float]:
    """The joint velocities (4) that add `lack` of speed along `normal` to a point whose
    Jacobian rows (3 x 4) are `rows`: the damped least-norm solve."""
    (a0, a1, a2, a3), (b0, b1, b2, b3), (d0, d1, d2, d3) = rows
    n0, n1, n2 = normal
    w0, w1, w2 = solve_damped3(
        a0 * a0 + a1 * a1 + a2 * a2 + a3 * a3,
        a0 * b0 + a1 * b1 + a2 * b2 + a3 * b3,
        a0 * d0 + a1 * d1 + a2 * d2 + a3 * d3,
        b0 * b0 + b1 * b1 + b2 * b2 + b3 * b3,
        b0 * d0 + b1 * d1 + b2 * d2 + b3 * d3,
        d0 * d0 + d1 * d1 + d2 * d2 + d3 * d3,
        [lack * n0, lack * n1, lack * n2],
        _DAMPING,
        0.0,
        1.0,
    )
    return [a * w0 + b * w1 + d * w2 for a, b, d in zip(*rows, strict=True)]

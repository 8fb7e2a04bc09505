"""The wrist SMS's command for one step, in plain floats (the mathematics of `wrist`).

Three joints against a 3-row orientation task: numpy's per-call cost would dominate, so the
small products are written out: the target frame from the goal's directions, the rotation
error, the feedforward of the arm's turn, C and the damped 3x3 solve.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from .bell import Bell, Movement
from .limits import solve_damped3, weight
from .params import WristParams

Vec = list[float]
Mat = list[list[float]]
Floats = Sequence[float]
Rows = Sequence[Sequence[float]]


def _unit(x: float, y: float, z: float) -> Vec:
    n = math.sqrt(x * x + y * y + z * z) or 1.0
    return [x / n, y / n, z / n]


def target_frame(goal: Floats, axes: Rows) -> Mat:
    """The hand rotation whose palm and metacarpus are the goal's first two directions."""
    p = _unit(goal[0], goal[1], goal[2])
    d = goal[3] * p[0] + goal[4] * p[1] + goal[5] * p[2]
    m = _unit(goal[3] - d * p[0], goal[4] - d * p[1], goal[5] - d * p[2])
    c = [p[1] * m[2] - p[2] * m[1], p[2] * m[0] - p[0] * m[2], p[0] * m[1] - p[1] * m[0]]
    (a00, a01, a02), (a10, a11, a12), (a20, a21, a22) = axes
    # world @ axes.T, world's columns being p, m, c
    return [
        [p[i] * a00 + m[i] * a01 + c[i] * a02, p[i] * a10 + m[i] * a11 + c[i] * a12,
         p[i] * a20 + m[i] * a21 + c[i] * a22]
        for i in range(3)
    ]  # fmt: skip


def hand_frame(rotation: Rows, axes: Rows) -> Mat:
    """The hand's palm, metacarpus and third axis in the world (rows of rotation @ axes)."""
    (a00, a01, a02), (a10, a11, a12), (a20, a21, a22) = axes
    return [
        [r0 * a00 + r1 * a10 + r2 * a20, r0 * a01 + r1 * a11 + r2 * a21,
         r0 * a02 + r1 * a12 + r2 * a22]
        for r0, r1, r2 in rotation
    ]  # fmt: skip


def signed_permutation(axes: Rows) -> tuple[tuple[int, float], ...] | None:
    """For axes that only permute the hand's axes and flip their signs (as the avatar's do):
    per hand axis, the rotation's column and the sign (`permuted_frame`); else None."""
    picks = []
    for j in range(3):
        column = [axes[k][j] for k in range(3)]
        k = max(range(3), key=lambda i: abs(column[i]))
        if abs(column[k]) != 1.0 or any(column[i] != 0.0 for i in range(3) if i != k):
            return None
        picks.append((k, column[k]))
    return tuple(picks)


def permuted_frame(rotation: Rows, picks: tuple[tuple[int, float], ...]) -> Mat:
    """`hand_frame` for axes that are a `signed_permutation`: the same numbers, exactly (the
    products by 1 and 0 it leaves out are exact)."""
    (k0, s0), (k1, s1), (k2, s2) = picks
    r0, r1, r2 = rotation  # the rows written out: a comprehension costs a call
    return [
        [s0 * r0[k0], s1 * r0[k1], s2 * r0[k2]],
        [s0 * r1[k0], s1 * r1[k1], s2 * r1[k2]],
        [s0 * r2[k0], s1 * r2[k1], s2 * r2[k2]],
    ]


def frame_error(goal: Floats, hand: Rows) -> Vec | None:
    """Axis * angle (world) taking the hand frame to the goal's, from the goal's first two
    directions and `hand_frame`; None near half a turn (use the array form)."""
    p0, p1, p2, g3, g4, g5 = goal[0:6]  # `_unit` written in, as every step runs this
    n = math.sqrt(p0 * p0 + p1 * p1 + p2 * p2) or 1.0
    p0, p1, p2 = p0 / n, p1 / n, p2 / n
    d = g3 * p0 + g4 * p1 + g5 * p2
    m0, m1, m2 = g3 - d * p0, g4 - d * p1, g5 - d * p2
    n = math.sqrt(m0 * m0 + m1 * m1 + m2 * m2) or 1.0
    m0, m1, m2 = m0 / n, m1 / n, m2 / n
    c0, c1, c2 = p1 * m2 - p2 * m1, p2 * m0 - p0 * m2, p0 * m1 - p1 * m0
    (h00, h01, h02), (h10, h11, h12), (h20, h21, h22) = hand
    # r = target @ current^T = (world axes of the goal) @ hand^T
    cos = 0.5 * (
        p0 * h00 + m0 * h01 + c0 * h02 + p1 * h10 + m1 * h11 + c1 * h12
        + p2 * h20 + m2 * h21 + c2 * h22 - 1.0
    )  # fmt: skip
    # the axis written out, and scaled term by term: a comprehension costs a call
    a0 = p2 * h10 + m2 * h11 + c2 * h12 - (p1 * h20 + m1 * h21 + c1 * h22)
    a1 = p0 * h20 + m0 * h21 + c0 * h22 - (p2 * h00 + m2 * h01 + c2 * h02)
    a2 = p1 * h00 + m1 * h01 + c1 * h02 - (p0 * h10 + m0 * h11 + c0 * h12)
    cos = max(-1.0, min(1.0, cos))
    angle = math.acos(cos)
    s = math.sin(angle)
    if s > 1e-6:
        k = 0.5 * angle / s
        return [k * a0, k * a1, k * a2]
    if cos > 0.0:
        return [0.5 * a0, 0.5 * a1, 0.5 * a2]
    return None


def absolute_command(
    e: Floats,
    jw: Rows,
    q: Floats,
    v: Floats,
    arm_rate: Floats,
    movement: Movement | None,
    bell: Bell,
    p: WristParams,
    lo: Floats,
    hi: Floats,
) -> Vec:
    """Joint velocities (3) for the rotation error e (world rotation vector)."""
    lead = p.loop.lead
    r0, r1, r2, r3 = arm_rate
    (
        (a0, a1, a2, a3, j00, j01, j02),
        (b0, b1, b2, b3, j10, j11, j12),
        (c0, c1, c2, c3, j20, j21, j22),
    ) = jw
    t0 = a0 * r0 + a1 * r1 + a2 * r2 + a3 * r3
    t1 = b0 * r0 + b1 * r1 + b2 * r2 + b3 * r3
    t2 = c0 * r0 + c1 * r1 + c2 * r2 + c3 * r3
    v0, v1, v2 = v
    e0, e1, e2 = e
    ep0 = e0 - lead * (j00 * v0 + j01 * v1 + j02 * v2 + t0)
    ep1 = e1 - lead * (j10 * v0 + j11 * v1 + j12 * v2 + t1)
    ep2 = e2 - lead * (j20 * v0 + j21 * v1 + j22 * v2 + t2)
    if movement is None:
        k = p.loop.track_gain
    else:
        d = math.sqrt(ep0 * ep0 + ep1 * ep1 + ep2 * ep2)
        k = bell.speed(movement, d) / d if d > 1e-12 else 0.0
    w = [k * ep0 - t0, k * ep1 - t1, k * ep2 - t2]
    q0, q1, q2 = q
    lo0, lo1, lo2 = lo
    hi0, hi1, hi2 = hi
    margin = p.limit_margin
    ca = weight(j00 * e0 + j10 * e1 + j20 * e2, q0, lo0, hi0, margin)
    cb = weight(j01 * e0 + j11 * e1 + j21 * e2, q1, lo1, hi1, margin)
    cc = weight(j02 * e0 + j12 * e1 + j22 * e2, q2, lo2, hi2, margin)
    # rows of J C, and the entries of the symmetric J C J^T
    k00, k01, k02 = j00 * ca, j01 * cb, j02 * cc
    k10, k11, k12 = j10 * ca, j11 * cb, j12 * cc
    k20, k21, k22 = j20 * ca, j21 * cb, j22 * cc
    x0, x1, x2 = solve_damped3(
        k00 * j00 + k01 * j01 + k02 * j02,
        k00 * j10 + k01 * j11 + k02 * j12,
        k00 * j20 + k01 * j21 + k02 * j22,
        k10 * j10 + k11 * j11 + k12 * j12,
        k10 * j20 + k11 * j21 + k12 * j22,
        k20 * j20 + k21 * j21 + k22 * j22,
        w,
        p.damping,
        0.0,
        1.0,
    )
    return [
        k00 * x0 + k10 * x1 + k20 * x2,
        k01 * x0 + k11 * x1 + k21 * x2,
        k02 * x0 + k12 * x1 + k22 * x2,
    ]


def relative_command(
    goal: Floats, q: Floats, v: Floats, movement: Movement | None, bell: Bell, p: WristParams
) -> Vec:
    """Joint velocities (3) driving the wrist angles to the goal's (joint space)."""
    lead = p.loop.lead
    q0, q1, q2 = q
    v0, v1, v2 = v
    ep0, ep1, ep2 = goal[6] - q0 - lead * v0, goal[7] - q1 - lead * v1, goal[8] - q2 - lead * v2
    if movement is None:
        k = p.loop.track_gain
    else:
        d = max(abs(ep0), abs(ep1), abs(ep2))
        k = bell.speed(movement, d) / d if d > 1e-12 else 0.0
    return [k * ep0, k * ep1, k * ep2]

"""The arm SMS's command for one step, in plain floats.

The arm drives 4 joints against a 3-row task: at that size numpy's per-call cost is most
of the time, so the chain of small products is written out here (the matrix form is in
`tests/control/test_commands.py`). The mathematics of the docstring of `arm`: the bell (or
the coarticulated pull) on the predicted palm, C, the posture pull in the null space, one
damped 3x3 solve.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from .bell import Bell, Movement
from .limits import solve_damped3, weight
from .params import ArmParams

Vec = list[float]
Floats = Sequence[float]


@dataclass
class ArmInputs:
    """One step's state, as float lists: palm x, goal, the goal's reachable proxy, the
    position Jacobian rows j (3 x 4: further columns are not read), joint angles q and
    velocities v (4)."""

    x: Floats
    goal: Floats
    proxy: Floats
    j: Sequence[Floats]
    q: Floats
    v: Floats
    posture: Floats
    carry: Floats | None
    holding: bool


def arm_command(
    s: ArmInputs, movement: Movement | None, bell: Bell, p: ArmParams, lo: Vec, hi: Vec
) -> tuple[Vec, float]:
    """Joint velocity command (4, not yet bounded by `max_speed`: the filter does it) and
    the predicted distance the bell read (or 0)."""
    loop = p.loop
    j0, j1, j2 = s.j
    v0, v1, v2, v3 = s.v
    lead = loop.lead
    jv0 = j0[0] * v0 + j0[1] * v1 + j0[2] * v2 + j0[3] * v3
    jv1 = j1[0] * v0 + j1[1] * v1 + j1[2] * v2 + j1[3] * v3
    jv2 = j2[0] * v0 + j2[1] * v1 + j2[2] * v2 + j2[3] * v3
    x0, x1, x2 = s.x
    g0, g1, g2 = s.goal
    e0, e1, e2 = x0 - g0, x1 - g1, x2 - g2
    ep0, ep1, ep2 = e0 + lead * jv0, e1 + lead * jv1, e2 + lead * jv2
    dp = 0.0
    top_hand = p.max_hand_speed
    if movement is not None:
        r0, r1, r2 = s.proxy
        rp0, rp1, rp2 = x0 - r0 + lead * jv0, x1 - r1 + lead * jv1, x2 - r2 + lead * jv2
        dp = math.sqrt(rp0 * rp0 + rp1 * rp1 + rp2 * rp2)
        norm = math.sqrt(ep0 * ep0 + ep1 * ep1 + ep2 * ep2)
        speed = min(bell.speed(movement, dp), top_hand)
        k = -speed / norm if norm > 1e-12 else 0.0
        xd0, xd1, xd2 = k * ep0, k * ep1, k * ep2
    else:
        gain = -loop.track_gain
        xd0, xd1, xd2 = gain * ep0, gain * ep1, gain * ep2
    if s.carry is not None:
        c0, c1, c2 = s.carry
        xd0, xd1, xd2 = xd0 + c0, xd1 + c1, xd2 + c2
    if movement is None or s.carry is not None:
        fast = math.sqrt(xd0 * xd0 + xd1 * xd1 + xd2 * xd2)
        if fast > top_hand:
            f = top_hand / fast
            xd0, xd1, xd2 = xd0 * f, xd1 * f, xd2 * f
    # C: the descent direction -J^T e decides which limit a joint is pushed towards
    a0, a1, a2, a3 = j0[0:4]
    b0, b1, b2, b3 = j1[0:4]
    d0, d1, d2, d3 = j2[0:4]
    q0, q1, q2, q3 = s.q
    lo0, lo1, lo2, lo3 = lo
    hi0, hi1, hi2, hi3 = hi
    margin = p.limit_margin
    ca = weight(-(a0 * e0 + b0 * e1 + d0 * e2), q0, lo0, hi0, margin)
    cb = weight(-(a1 * e0 + b1 * e1 + d1 * e2), q1, lo1, hi1, margin)
    cc = weight(-(a2 * e0 + b2 * e1 + d2 * e2), q2, lo2, hi2, margin)
    cd = weight(-(a3 * e0 + b3 * e1 + d3 * e2), q3, lo3, hi3, margin)
    # rows of J C
    ka0, ka1, ka2, ka3 = a0 * ca, a1 * cb, a2 * cc, a3 * cd
    kb0, kb1, kb2, kb3 = b0 * ca, b1 * cb, b2 * cc, b3 * cd
    kd0, kd1, kd2, kd3 = d0 * ca, d1 * cb, d2 * cc, d3 * cd
    if s.holding:
        u0 = u1 = u2 = u3 = 0.0
    else:  # the posture pull, in the same solve: its part in the task is taken out
        gp = p.posture_gain
        n0, n1, n2, n3 = s.posture
        u0, u1 = gp * ca * (n0 - q0), gp * cb * (n1 - q1)
        u2, u3 = gp * cc * (n2 - q2), gp * cd * (n3 - q3)
    w0, w1, w2 = solve_damped3(
        ka0 * a0 + ka1 * a1 + ka2 * a2 + ka3 * a3,
        ka0 * b0 + ka1 * b1 + ka2 * b2 + ka3 * b3,
        ka0 * d0 + ka1 * d1 + ka2 * d2 + ka3 * d3,
        kb0 * b0 + kb1 * b1 + kb2 * b2 + kb3 * b3,
        kb0 * d0 + kb1 * d1 + kb2 * d2 + kb3 * d3,
        kd0 * d0 + kd1 * d1 + kd2 * d2 + kd3 * d3,
        [
            xd0 - (a0 * u0 + a1 * u1 + a2 * u2 + a3 * u3),
            xd1 - (b0 * u0 + b1 * u1 + b2 * u2 + b3 * u3),
            xd2 - (d0 * u0 + d1 * u1 + d2 * u2 + d3 * u3),
        ],
        p.damping,
        p.singular_damping,
        p.manipulability,
    )
    qd = [
        u0 + ka0 * w0 + kb0 * w1 + kd0 * w2,
        u1 + ka1 * w0 + kb1 * w1 + kd1 * w2,
        u2 + ka2 * w0 + kb2 * w1 + kd2 * w2,
        u3 + ka3 * w0 + kb3 * w1 + kd3 * w2,
    ]
    return qd, dp

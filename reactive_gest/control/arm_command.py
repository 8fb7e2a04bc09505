"""The arm SMS's command for one step, in plain floats.

The arm drives 4 joints against a 3-row task: at that size numpy's per-call cost is most
of the time, so the chain of small products of `ArmSms.step_with` is written out here.
Same mathematics as the docstring of `arm`: the bell (or the coarticulated pull) on the
predicted palm, C, the posture pull in the null space, one damped 3x3 solve.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from .bell import Bell, Movement
from .limits import solve_damped3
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
    """Joint velocity command (4) and the predicted distance the bell read (or 0)."""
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
    q, margin = s.q, p.limit_margin
    c = []
    for k4 in range(4):
        down = -(j0[k4] * e0 + j1[k4] * e1 + j2[k4] * e2)
        room = (hi[k4] - q[k4]) if down > 0.0 else (q[k4] - lo[k4])
        u = min(max(room / margin, 0.0), 1.0)
        c.append(u * u * (3.0 - 2.0 * u))
    ca, cb, cc, cd = c
    jc0 = [j0[0] * ca, j0[1] * cb, j0[2] * cc, j0[3] * cd]
    jc1 = [j1[0] * ca, j1[1] * cb, j1[2] * cc, j1[3] * cd]
    jc2 = [j2[0] * ca, j2[1] * cb, j2[2] * cc, j2[3] * cd]
    if s.holding:
        pull = [0.0, 0.0, 0.0, 0.0]
    else:
        gp, post = p.posture_gain, s.posture
        pull = [gp * c[k4] * (post[k4] - q[k4]) for k4 in range(4)]

    def dot(a: Floats, b: Floats) -> float:
        return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]

    rhs = [xd0 - dot(j0, pull), xd1 - dot(j1, pull), xd2 - dot(j2, pull)]

    w0, w1, w2 = solve_damped3(
        dot(jc0, j0),
        dot(jc0, j1),
        dot(jc0, j2),
        dot(jc1, j1),
        dot(jc1, j2),
        dot(jc2, j2),
        rhs,
        p.damping,
        p.singular_damping,
        p.manipulability,
    )
    top = loop.max_speed
    qd = []
    for k4 in range(4):
        value = pull[k4] + jc0[k4] * w0 + jc1[k4] * w1 + jc2[k4] * w2
        qd.append(min(max(value, -top), top))
    return qd, dp

"""The arm SMS's command for one step, in plain floats.

The arm drives 4 joints against a 3-row task: at that size numpy's per-call cost is most
of the time, so the chain of small products of `ArmSms.step_with` is written out here.
Same mathematics as the docstring of `arm`: the bell (or the coarticulated pull) on the
predicted palm, C, the posture pull in the null space, one damped 3x3 solve.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .bell import Bell, Movement
from .limits import solve_damped3
from .params import ArmParams

Vec = list[float]


@dataclass
class ArmInputs:
    """One step's state, as float lists: palm x, goal, the goal's reachable proxy, the
    position Jacobian rows j (3 x 4), joint angles q and velocities v (4)."""

    x: Vec
    goal: Vec
    proxy: Vec
    j: list[Vec]
    q: Vec
    v: Vec
    posture: Vec
    carry: Vec | None
    holding: bool


def arm_command(
    s: ArmInputs, movement: Movement | None, bell: Bell, p: ArmParams, lo: Vec, hi: Vec
) -> tuple[Vec, float]:
    """Joint velocity command (4) and the predicted distance the bell read (or 0)."""
    loop = p.loop
    j0, j1, j2 = s.j
    v0, v1, v2, v3 = s.v
    lead = loop.lead
    jv = [r[0] * v0 + r[1] * v1 + r[2] * v2 + r[3] * v3 for r in s.j]
    e = [s.x[0] - s.goal[0], s.x[1] - s.goal[1], s.x[2] - s.goal[2]]
    ep = [e[0] + lead * jv[0], e[1] + lead * jv[1], e[2] + lead * jv[2]]
    dp = 0.0
    if movement is not None:
        rp = [s.x[i] - s.proxy[i] + loop.lead * jv[i] for i in range(3)]
        dp = math.sqrt(rp[0] * rp[0] + rp[1] * rp[1] + rp[2] * rp[2])
        norm = math.sqrt(ep[0] * ep[0] + ep[1] * ep[1] + ep[2] * ep[2])
        speed = min(bell.speed(movement, dp), p.max_hand_speed)
        k = -speed / norm if norm > 1e-12 else 0.0
        xd = [k * ep[i] for i in range(3)]
    else:
        xd = [-loop.track_gain * ep[i] for i in range(3)]
    if s.carry is not None:
        xd = [xd[i] + s.carry[i] for i in range(3)]
    if movement is None or s.carry is not None:
        fast = math.sqrt(xd[0] * xd[0] + xd[1] * xd[1] + xd[2] * xd[2])
        if fast > p.max_hand_speed:
            xd = [v * (p.max_hand_speed / fast) for v in xd]
    # C: the descent direction -J^T e decides which limit a joint is pushed towards
    c = []
    for k in range(4):
        down = -(j0[k] * e[0] + j1[k] * e[1] + j2[k] * e[2])
        room = (hi[k] - s.q[k]) if down > 0.0 else (s.q[k] - lo[k])
        u = min(max(room / p.limit_margin, 0.0), 1.0)
        c.append(u * u * (3.0 - 2.0 * u))
    jc = [[r[k] * c[k] for k in range(4)] for r in s.j]
    if s.holding:
        pull = [0.0, 0.0, 0.0, 0.0]
    else:
        pull = [p.posture_gain * c[k] * (s.posture[k] - s.q[k]) for k in range(4)]

    def dot(a: Vec, b: Vec) -> float:
        return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]

    rhs = [xd[0] - dot(j0, pull), xd[1] - dot(j1, pull), xd[2] - dot(j2, pull)]

    w = solve_damped3(
        dot(jc[0], j0),
        dot(jc[0], j1),
        dot(jc[0], j2),
        dot(jc[1], j1),
        dot(jc[1], j2),
        dot(jc[2], j2),
        rhs,
        p.damping,
        p.singular_damping,
        p.manipulability,
    )
    top = loop.max_speed
    qd = []
    for k in range(4):
        value = pull[k] + jc[0][k] * w[0] + jc[1][k] * w[1] + jc[2][k] * w[2]
        qd.append(min(max(value, -top), top))
    return qd, dp

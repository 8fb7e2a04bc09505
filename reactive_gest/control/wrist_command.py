"""The wrist SMS's command for one step, in plain floats (the mathematics of `wrist`).

Three joints against a 3-row orientation task: numpy's per-call cost would dominate, so the
small products are written out: the target frame from the goal's directions, the rotation
error, the feedforward of the arm's turn, C and the damped 3x3 solve.
"""

from __future__ import annotations

import math

from .bell import Bell, Movement
from .limits import solve_damped3
from .params import WristParams

Vec = list[float]
Mat = list[list[float]]


def _unit(x: float, y: float, z: float) -> Vec:
    n = math.sqrt(x * x + y * y + z * z) or 1.0
    return [x / n, y / n, z / n]


def target_frame(goal: Vec, axes: Mat) -> Mat:
    """The hand rotation whose palm and metacarpus are the goal's first two directions."""
    p = _unit(goal[0], goal[1], goal[2])
    d = goal[3] * p[0] + goal[4] * p[1] + goal[5] * p[2]
    m = _unit(goal[3] - d * p[0], goal[4] - d * p[1], goal[5] - d * p[2])
    c = [p[1] * m[2] - p[2] * m[1], p[2] * m[0] - p[0] * m[2], p[0] * m[1] - p[1] * m[0]]
    world = [[p[i], m[i], c[i]] for i in range(3)]
    return [[sum(world[i][k] * axes[j][k] for k in range(3)) for j in range(3)] for i in range(3)]


def rotation_vector(current: Mat, target: Mat) -> Vec | None:
    """Axis * angle taking `current` to `target`; None near half a turn (use the array form)."""
    r = [[sum(target[i][k] * current[j][k] for k in range(3)) for j in range(3)] for i in range(3)]
    cos = max(-1.0, min(1.0, 0.5 * (r[0][0] + r[1][1] + r[2][2] - 1.0)))
    angle = math.acos(cos)
    axis = [r[2][1] - r[1][2], r[0][2] - r[2][0], r[1][0] - r[0][1]]
    s = math.sin(angle)
    if s > 1e-6:
        k = 0.5 * angle / s
        return [k * a for a in axis]
    if cos > 0.0:
        return [0.5 * a for a in axis]
    return None


def absolute_command(
    e: Vec,
    jw: Mat,
    q: Vec,
    v: Vec,
    arm_rate: Vec,
    movement: Movement | None,
    bell: Bell,
    p: WristParams,
    lo: Vec,
    hi: Vec,
) -> Vec:
    """Joint velocities (3) for the rotation error e (world rotation vector)."""
    lead = p.loop.lead
    turn = [sum(jw[i][k] * arm_rate[k] for k in range(4)) for i in range(3)]
    j = [row[4:7] for row in jw]
    ep = [
        e[i] - lead * (j[i][0] * v[0] + j[i][1] * v[1] + j[i][2] * v[2] + turn[i]) for i in range(3)
    ]
    if movement is None:
        w = [p.loop.track_gain * ep[i] for i in range(3)]
    else:
        d = math.sqrt(ep[0] * ep[0] + ep[1] * ep[1] + ep[2] * ep[2])
        k = bell.speed(movement, d) / d if d > 1e-12 else 0.0
        w = [k * ep[i] for i in range(3)]
    w = [w[i] - turn[i] for i in range(3)]
    c = []
    for k in range(3):
        up = j[0][k] * e[0] + j[1][k] * e[1] + j[2][k] * e[2]
        room = (hi[k] - q[k]) if up > 0.0 else (q[k] - lo[k])
        u = min(max(room / p.limit_margin, 0.0), 1.0)
        c.append(u * u * (3.0 - 2.0 * u))
    jc = [[j[i][k] * c[k] for k in range(3)] for i in range(3)]

    def dot(a: Vec, b: Vec) -> float:
        return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]

    x = solve_damped3(
        dot(jc[0], j[0]),
        dot(jc[0], j[1]),
        dot(jc[0], j[2]),
        dot(jc[1], j[1]),
        dot(jc[1], j[2]),
        dot(jc[2], j[2]),
        w,
        p.damping,
        0.0,
        1.0,
    )
    return [jc[0][k] * x[0] + jc[1][k] * x[1] + jc[2][k] * x[2] for k in range(3)]


def relative_command(
    goal: Vec, q: Vec, v: Vec, movement: Movement | None, bell: Bell, p: WristParams
) -> Vec:
    """Joint velocities (3) driving the wrist angles to the goal's (joint space)."""
    lead = p.loop.lead
    ep = [goal[6 + k] - q[k] - lead * v[k] for k in range(3)]
    if movement is None:
        return [p.loop.track_gain * x for x in ep]
    d = max(abs(ep[0]), abs(ep[1]), abs(ep[2]))
    k = bell.speed(movement, d) / d if d > 1e-12 else 0.0
    return [k * x for x in ep]

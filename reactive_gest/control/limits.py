"""C of Fig. 10: the articulatory constraints as a diagonal weight on each joint.

A joint far from its limits has weight 1; within `margin` of a limit, and only when the
descent direction pushes it towards that limit, its weight falls smoothly to 0, so the
other joints take over the task instead of the loop grinding into the stop. The filter's
state is also clipped at the limits (`filter`), so no step ever exceeds them.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

Array = npt.NDArray[np.float64]


def constraint_weights(
    q: Array, direction: Array, lower: Array, upper: Array, margin: float
) -> Array:
    """Diagonal of C for joint angles q moving along `direction` (same shape as q).

    Plain floats: chains have 3 or 4 driven joints, where numpy's per-call cost dominates.
    """
    rows = zip(q.tolist(), direction.tolist(), lower.tolist(), upper.tolist(), strict=True)
    return np.array([weight(di, qi, lo, hi, margin) for qi, di, lo, hi in rows])


def weight(push: float, q: float, lo: float, hi: float, margin: float) -> float:
    """C's weight of one joint at angle q: 1 away from the limit it is pushed towards (the
    upper one if `push` > 0), falling smoothly to 0 on that limit over `margin`."""
    x = ((hi - q) if push > 0.0 else (q - lo)) / margin
    x = 0.0 if x < 0.0 else (1.0 if x > 1.0 else x)
    return x * x * (3.0 - 2.0 * x)


def damped_inverse_apply(
    jc: Array, j: Array, damping: float, v: Array, singular: float = 0.0, threshold: float = 1.0
) -> Array:
    """C J^T (J C J^T + mu^2 I)^-1 v, with jc = J C (columns of J scaled by C).

    mu is `damping`, raised towards `singular` as the manipulability sqrt(det(J C J^T))
    falls below `threshold` (a stretched arm, a joint on its stop): the loop then gives
    up speed along the lost direction instead of spinning the joints.
    J has 3 rows (a position or an angular velocity): the symmetric 3x3 system is solved
    by its adjugate in plain floats, several times faster than a general solver here.
    """
    (a, b, c), (_, d, e), (_, _, f) = (jc @ j.T).tolist()
    w = solve_damped3(a, b, c, d, e, f, v.tolist(), damping, singular, threshold)
    out: Array = jc.T @ np.array(w)
    return out


def solve_damped3(
    a: float,
    b: float,
    c: float,
    d: float,
    e: float,
    f: float,
    v: list[float],
    damping: float,
    singular: float,
    threshold: float,
) -> tuple[float, float, float]:
    """(A + mu^2 I)^-1 v for the symmetric A = [[a, b, c], [b, d, e], [c, e, f]]."""
    mu2 = damping * damping
    if singular > 0.0:
        det0 = a * (d * f - e * e) - b * (b * f - c * e) + c * (b * e - c * d)
        lack = 1.0 - math.sqrt(max(det0, 0.0)) / threshold
        if lack > 0.0:
            mu2 += singular * singular * lack * lack
    a += mu2
    d += mu2
    f += mu2
    c00, c01, c02 = d * f - e * e, c * e - b * f, b * e - c * d
    c11, c12, c22 = a * f - c * c, b * c - a * e, a * d - b * b
    det = a * c00 + b * c01 + c * c02
    x, y, z = v
    return (
        (c00 * x + c01 * y + c02 * z) / det,
        (c01 * x + c11 * y + c12 * z) / det,
        (c02 * x + c12 * y + c22 * z) / det,
    )

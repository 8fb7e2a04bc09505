"""C of Fig. 10: the articulatory constraints as a diagonal weight on each joint.

A joint far from its limits has weight 1; within `margin` of a limit, and only when the
descent direction pushes it towards that limit, its weight falls smoothly to 0, so the
other joints take over the task instead of the loop grinding into the stop. The filter's
state is also clipped at the limits (`JointFilter.clamp`), so no step ever exceeds them.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

Array = npt.NDArray[np.float64]


def constraint_weights(
    q: Array, direction: Array, lower: Array, upper: Array, margin: float
) -> Array:
    """Diagonal of C for joint angles q moving along `direction` (same shape as q)."""
    room = np.where(direction > 0.0, upper - q, q - lower)
    x = np.clip(room / margin, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


def damped_inverse_apply(jc: Array, j: Array, damping: float, v: Array) -> Array:
    """C J^T (J C J^T + damping^2 I)^-1 v, with jc = J C (columns of J scaled by C)."""
    a = jc @ j.T
    a[np.diag_indices_from(a)] += damping * damping
    return jc.T @ np.linalg.solve(a, v)

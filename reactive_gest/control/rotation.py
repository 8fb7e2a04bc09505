"""Small rotation helpers for the wrist SMS: target frames and rotation errors."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import numpy.typing as npt

Array = npt.NDArray[np.float64]
DirectionOf = Callable[[Array], Array]


def hand_axes(palm_normal: DirectionOf, metacarpus: DirectionOf) -> Array:
    """The hand-frame basis [palm, metacarpus, palm x metacarpus] in hand coordinates.

    Read off the avatar's own helpers at the identity, so no hand-frame convention is
    assumed here.
    """
    eye = np.eye(3)
    n = np.asarray(palm_normal(eye), dtype=np.float64)
    m = np.asarray(metacarpus(eye), dtype=np.float64)
    return np.column_stack((n, m, np.cross(n, m)))


def target_rotation(palm: Array, metacarpus: Array, axes: Array) -> Array:
    """The hand rotation whose palm normal and metacarpus are the given unit vectors."""
    px, py, pz = palm.tolist()
    mx, my, mz = metacarpus.tolist()
    world = np.array(
        ((px, mx, py * mz - pz * my), (py, my, pz * mx - px * mz), (pz, mz, px * my - py * mx))
    )
    out: Array = world @ axes.T
    return out


def rotation_error(current: Array, target: Array) -> Array:
    """Rotation vector (axis * angle, world frame) taking `current` to `target`."""
    r = target @ current.T
    cos = max(-1.0, min(1.0, 0.5 * (r[0, 0] + r[1, 1] + r[2, 2] - 1.0)))
    angle = math.acos(cos)
    axis: Array = np.array((r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]))
    s = math.sin(angle)
    if s > 1e-6:
        return axis * (0.5 * angle / s)
    if cos > 0.0:  # small angle: the skew part is the rotation vector
        return 0.5 * axis
    # half a turn: the axis is the column of r + I with the largest norm
    b = r + np.eye(3)
    k = int(np.argmax(np.linalg.norm(b, axis=0)))
    return b[:, k] / np.linalg.norm(b[:, k]) * math.pi

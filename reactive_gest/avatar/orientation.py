"""Hand orientation (paper 4.2.4): a target hand frame, and the forearm/wrist angles
that realise it within the joint limits, or come nearest.

Only the last three arm joints (forearm rotation, wrist flexion, wrist deviation) move:
the arm's position is the movement's business, the orientation is the wrist's. The
solver is a projected Gauss-Newton on the rotation error (world-frame log map) from a
few starting forearm rotations; joints that sit at a limit and are pushed further are
frozen for that step, so the answer slides along the limits to the nearest frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..qsl.ast import Direction, Orientation
from .arm import ArmChain
from .errors import AvatarError

Arr = NDArray[np.float64]
WRIST_JOINTS = (4, 5, 6)  # forearm rotation, wrist flexion, wrist deviation in chain order
REACHED_RAD = 1e-4  # an orientation within this angle of the target counts as reached
_STARTS = 5
_ITERATIONS = 40


@dataclass(frozen=True)
class WristSolution:
    """Arm angles (7,) with only the wrist-side joints changed, and how far from the target."""

    q: Arr
    error_rad: float
    reachable: bool


def _unit(direction: Direction) -> Arr:
    return np.array(direction.vector, dtype=np.float64)


def orientation_target(orientation: Orientation) -> tuple[Arr, Arr]:
    """Palm normal and metacarpus direction (unit, body frame), metacarpus made
    perpendicular to the palm normal; parallel directions are an AvatarError."""
    palm, meta = _unit(orientation.palm), _unit(orientation.metacarpus)
    return frame_vectors(palm, meta, f"{orientation.span}: orientation")


def frame_vectors(palm: Arr, metacarpus: Arr, where: str = "orientation") -> tuple[Arr, Arr]:
    """(palm, metacarpus) normalised, metacarpus orthogonalised against palm."""
    n = np.asarray(palm, dtype=np.float64)
    norm = float(np.linalg.norm(n))
    if not math.isfinite(norm) or norm < 1e-12:
        raise AvatarError(f"{where}: the palm direction is zero")
    n = n / norm
    m = np.asarray(metacarpus, dtype=np.float64)
    m = m - (m @ n) * n
    if np.linalg.norm(m) < 1e-6:
        raise AvatarError(f"{where}: palm and metacarpus directions are parallel")
    return n, m / np.linalg.norm(m)


def target_rotation(palm: Arr, metacarpus: Arr) -> Arr:
    """The hand frame with x = metacarpus, z = palm normal (see arm.py)."""
    n, m = frame_vectors(palm, metacarpus)
    return np.column_stack([m, np.cross(n, m), n])


def rotation_error(current: Arr, target: Arr) -> Arr:
    """Rotation vector (world frame) that turns ``current`` into ``target``."""
    rel = target @ current.T
    cos = max(-1.0, min(1.0, (float(np.trace(rel)) - 1.0) / 2.0))
    angle = math.acos(cos)
    axis = np.array([rel[2, 1] - rel[1, 2], rel[0, 2] - rel[2, 0], rel[1, 0] - rel[0, 1]])
    s = float(np.linalg.norm(axis))
    if s < 1e-12:
        if angle < 1e-6:
            return np.zeros(3)
        # half a turn: the axis is the eigenvector of rel for eigenvalue 1
        w, v = np.linalg.eigh((rel + rel.T) / 2.0)
        return np.asarray(v[:, int(np.argmax(w))] * angle)
    return np.asarray(axis / s * angle)


def _solve_from(arm: ArmChain, q: Arr, target: Arr) -> tuple[Arr, float]:
    idx = list(WRIST_JOINTS)
    lo, hi = arm.lower[idx], arm.upper[idx]
    for _ in range(_ITERATIONS):
        pose, _, jw = arm.kinematics(q)
        err = rotation_error(pose.rotation, target)
        if np.linalg.norm(err) < 1e-12:
            break
        cols = jw[:, idx]
        free = np.ones(3, dtype=bool)
        for _ in range(3):
            step = np.zeros(3)
            step[free] = np.linalg.lstsq(cols[:, free], err, rcond=1e-9)[0]
            blocked = free & (
                ((q[idx] <= lo + 1e-12) & (step < 0)) | ((q[idx] >= hi - 1e-12) & (step > 0))
            )
            if not blocked.any():
                break
            free &= ~blocked
            if not free.any():
                break
        q = q.copy()
        q[idx] = np.clip(q[idx] + step, lo, hi)
        if np.max(np.abs(step)) < 1e-12:
            break
    pose = arm.fk(q)
    return q, float(np.linalg.norm(rotation_error(pose.rotation, target)))


def wrist_angles_for(arm: ArmChain, q: Arr, palm: Arr, metacarpus: Arr) -> WristSolution:
    """Forearm rotation and wrist angles putting the hand frame at (palm, metacarpus)."""
    q = arm.clip(np.asarray(q, dtype=np.float64).copy())
    target = target_rotation(palm, metacarpus)
    best: tuple[Arr, float] | None = None
    i, rest = WRIST_JOINTS[0], list(WRIST_JOINTS[1:])
    starts = [q.copy()]  # the current posture first, then a spread of forearm rotations
    for angle in np.linspace(arm.lower[i], arm.upper[i], _STARTS):
        q0 = q.copy()
        q0[i] = angle
        q0[rest] = np.clip(0.0, arm.lower[rest], arm.upper[rest])
        starts.append(q0)
    for q0 in starts:
        candidate = _solve_from(arm, q0, target)
        if best is None or candidate[1] < best[1] - 1e-12:
            best = candidate
        if best[1] < 1e-10:
            break
    assert best is not None
    return WristSolution(best[0], best[1], best[1] < REACHED_RAD)


def wrist_angles_from(arm: ArmChain, q: Arr, palm: Arr, metacarpus: Arr) -> WristSolution:
    """`wrist_angles_for` searched from the posture q alone: for a posture near one whose
    answer is known (q holding it), at a sixth of the cost."""
    q = arm.clip(np.asarray(q, dtype=np.float64).copy())
    found, error = _solve_from(arm, q, target_rotation(palm, metacarpus))
    return WristSolution(found, error, error < REACHED_RAD)

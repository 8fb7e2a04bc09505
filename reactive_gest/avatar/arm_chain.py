"""Reducing an arm of the kinematic tree to the compact form ArmChain runs on.

Each of the 7 joints becomes a step: a fixed translation and (if not identity) a fixed
rotation from the previous joint's frame, then a rotation about one coordinate axis with
a sign. A joint whose URDF axis is not a coordinate axis is rewritten exactly: with A
taking z to the axis, Rot(a, q) = A Rz(q) A^T, and A, A^T are folded into the fixed parts.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from .errors import AvatarError
from .tree import KinematicTree

Arr = NDArray[np.float64]
Side = Literal["left", "right"]
SIDES: tuple[Side, Side] = ("right", "left")
ARM_JOINTS = 7


@dataclass(frozen=True)
class Step:
    """One joint: translate, rotate by a constant (None = identity), turn about an axis."""

    translation: Arr
    rotation: Arr | None
    axis: int  # 0, 1, 2 for x, y, z
    sign: float


@dataclass(frozen=True)
class ArmGeometry:
    """Everything ArmChain needs, read off the tree once."""

    side: Side
    joint_names: tuple[str, ...]
    joint_indices: tuple[int, ...]
    lower: Arr
    upper: Arr
    steps: tuple[Step, ...]
    end_translation: Arr
    end_rotation: Arr
    shoulder: Arr
    elbow: tuple[int, Arr]  # (joint index whose frame carries it, offset in that frame)
    wrist: tuple[int, Arr]
    upper_arm_length: float
    forearm_length: float
    hand_length: float


def _to_z(axis: Arr) -> Arr:
    """A rotation taking e_z to ``axis``."""
    helper = np.array([1.0, 0.0, 0.0]) if abs(axis[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(helper, axis)
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(axis, x), axis])


def arm_geometry(tree: KinematicTree, side: Side, source: str) -> ArmGeometry:
    """Walk from ``{side}_palm`` to the root and reduce the 7 revolute joints on the way."""
    palm, elbow, wrist = f"{side}_palm", f"{side}_elbow", f"{side}_wrist"
    for frame in (palm, elbow, wrist, f"{side}_shoulder"):
        if frame not in tree.index:
            raise AvatarError(f"{source}: the avatar has no link {frame!r} (needed by the arm)")
    chain = tree.chain(palm)
    moving = [link for link in chain if link.q_index >= 0]
    if len(moving) != ARM_JOINTS:
        raise AvatarError(
            f"{source}: link {palm!r}: {len(moving)} revolute joints lead to it, expected 7"
        )
    rot, trans = np.eye(3), np.zeros(3)  # the fixed transform accumulated since the last joint
    steps: list[Step] = []
    marks: dict[str, tuple[int, Arr]] = {}
    carry = np.eye(3)  # A^T of the previous joint, to fold into the next fixed part
    for link in chain:
        trans = trans + rot @ link.translation
        rot = rot @ link.rotation
        if link.q_index >= 0:
            rot, trans = carry @ rot, carry @ trans
            axis = link.axis
            k = int(np.argmax(np.abs(axis)))
            if abs(abs(axis[k]) - 1.0) < 1e-12:
                sign, carry = float(np.sign(axis[k])), np.eye(3)
            else:
                a = _to_z(axis)
                rot, k, sign, carry = rot @ a, 2, 1.0, a.T
            fixed = None if np.allclose(rot, np.eye(3), atol=1e-15, rtol=0) else rot
            steps.append(Step(trans, fixed, k, sign))
            rot, trans = np.eye(3), np.zeros(3)
        if link.name in (elbow, wrist):
            marks[link.name] = (len(steps) - 1, carry @ trans)
    end_translation, end_rotation = carry @ trans, carry @ rot
    names = tuple(tree.joints[link.q_index].name for link in moving)
    indices = tuple(link.q_index for link in moving)
    lower = np.array([tree.joints[i].lower for i in indices])
    upper = np.array([tree.joints[i].upper for i in indices])
    for name in (elbow, wrist):
        if name not in marks or marks[name][0] < 0:
            raise AvatarError(f"{source}: link {name!r} is not between the arm's joints")
    shoulder = _rest_position(tree, f"{side}_shoulder")
    el, wr, pa = (_rest_position(tree, n) for n in (elbow, wrist, palm))
    return ArmGeometry(
        side, names, indices, lower, upper, tuple(steps), end_translation, end_rotation,
        shoulder, marks[elbow], marks[wrist], float(np.linalg.norm(el - shoulder)),
        float(np.linalg.norm(wr - el)), float(np.linalg.norm(pa - wr)),
    )  # fmt: skip


def _rest_position(tree: KinematicTree, link: str) -> Arr:
    _, pos = tree.poses(np.zeros((1, len(tree.joints))))
    return np.asarray(pos[0, tree.index[link]])

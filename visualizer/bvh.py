"""BVH export: the avatar's hierarchy and a Motion's joint rotations, as Blender reads them.

Conventions (those of most motion-capture BVH files): Y up, the character facing +Z,
centimetres; OFFSETs are the bones in the avatar's rest pose, so zero rotations give the
rest pose; every joint has ``Zrotation Xrotation Yrotation`` channels (degrees, the
rotation R = Rz Rx Ry), the root also ``Xposition Yposition Zposition``. Joints are the
avatar frames named in the motion's ``point_names`` and the frames between them and the
root, under their own names, so a BVH reader's joint positions are the file's ``points``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from reactive_gest.avatar import Avatar

from ..motion import Motion, MotionFileError
from .frames import avatar_for

Arr = NDArray[np.float64]
#: Avatar frame (x right, y front, z up) to BVH (x left, y up, z front): a proper rotation.
TO_BVH = np.array([[-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]])
UNITS = 100.0  # centimetres per metre
END_SITE = 1.0  # cm: length given to a leaf's end site


def euler_zxy(rot: Arr) -> Arr:
    """Angles (z, x, y) in radians with rot = Rz(z) Rx(x) Ry(y), for (..., 3, 3)."""
    x = np.arcsin(np.clip(rot[..., 2, 1], -1.0, 1.0))
    z = np.arctan2(-rot[..., 0, 1], rot[..., 1, 1])
    y = np.arctan2(-rot[..., 2, 0], rot[..., 2, 2])
    locked = np.cos(x) < 1e-9  # gimbal lock: put all of the turn about z
    z = np.where(locked, np.arctan2(rot[..., 1, 0], rot[..., 0, 0]), z)
    y = np.where(locked, 0.0, y)
    return np.stack([z, x, y], axis=-1)


def _joints(avatar: Avatar, names: tuple[str, ...], source: str) -> list[int]:
    """Frame indices in the BVH: the named frames and their ancestors, parents first."""
    keep = {0}
    for name in names:
        if name not in avatar.tree.index:
            raise MotionFileError(f"{source}: point {name!r} is not a frame of the avatar")
        i = avatar.tree.index[name]
        while i > 0 and i not in keep:
            keep.add(i)
            i = avatar.tree.links[i].parent
    return sorted(keep)  # the tree lists parents before children


def bvh_text(motion: Motion) -> str:
    """The BVH file of ``motion`` (its avatar from the motion's height and dominant hand)."""
    avatar = avatar_for(motion)
    joints = _joints(avatar, motion.point_names, motion.source)
    parents = {i: avatar.tree.links[i].parent for i in joints}
    children: dict[int, list[int]] = {i: [] for i in joints}
    for i in joints[1:]:
        children[parents[i]].append(i)
    rot0, pos0 = avatar.frame_poses(avatar.rest_q[None, :])
    rot, pos = avatar.frame_poses(motion.q)
    world = rot[:, joints] @ np.swapaxes(rot0[:, joints], -1, -2)  # B_i = R_i R0_i^T
    slot = {j: k for k, j in enumerate(joints)}
    local = np.empty_like(world)
    local[:, 0] = world[:, 0]
    for k, j in enumerate(joints[1:], start=1):
        local[:, k] = np.swapaxes(world[:, slot[parents[j]]], -1, -2) @ world[:, k]
    local = TO_BVH @ local @ TO_BVH.T
    angles = np.degrees(euler_zxy(local))  # (N, K, 3)
    root = (pos[:, 0] @ TO_BVH.T) * UNITS

    lines = ["HIERARCHY"]
    order: list[int] = []  # the joints as the hierarchy lists them: depth first
    _write_joint(lines, 0, 0, avatar, pos0[0], parents, children, order)
    lines += ["MOTION", f"Frames: {motion.frames}", f"Frame Time: {1.0 / motion.rate:.8f}"]
    in_order = angles[:, [slot[j] for j in order]]
    values = np.concatenate([root, in_order.reshape(motion.frames, -1)], axis=1)
    lines += [" ".join(f"{v:.6f}" for v in row) for row in values]
    return "\n".join(lines) + "\n"


def _write_joint(lines: list[str], i: int, depth: int, avatar: Avatar, rest: Arr,
                 parents: dict[int, int], children: dict[int, list[int]],
                 order: list[int]) -> None:  # fmt: skip
    order.append(i)
    pad = "  " * depth
    name = avatar.tree.links[i].name
    offset = np.zeros(3) if i == 0 else TO_BVH @ (rest[i] - rest[parents[i]]) * UNITS
    lines.append(f"{pad}{'ROOT' if i == 0 else 'JOINT'} {name}")
    lines.append(f"{pad}{{")
    lines.append(f"{pad}  OFFSET {offset[0]:.6f} {offset[1]:.6f} {offset[2]:.6f}")
    channels = "Zrotation Xrotation Yrotation"
    if i == 0:
        lines.append(f"{pad}  CHANNELS 6 Xposition Yposition Zposition {channels}")
    else:
        lines.append(f"{pad}  CHANNELS 3 {channels}")
    for c in children[i]:
        _write_joint(lines, c, depth + 1, avatar, rest, parents, children, order)
    if not children[i]:
        bone = offset / max(float(np.linalg.norm(offset)), 1e-9) * END_SITE
        end = bone if np.linalg.norm(offset) > 1e-9 else np.array([0.0, END_SITE, 0.0])
        site = f"{pad}    OFFSET {end[0]:.6f} {end[1]:.6f} {end[2]:.6f}"
        lines += [f"{pad}  End Site", f"{pad}  {{", site, f"{pad}  }}"]
    lines.append(f"{pad}}}")


def write_bvh(path: Path | str, motion: Motion) -> None:
    """Write ``motion`` as a BVH file."""
    Path(path).write_text(bvh_text(motion), encoding="utf-8")

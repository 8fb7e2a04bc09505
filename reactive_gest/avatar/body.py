"""The solid body: the torso's box and the cranium's sphere, the avatar's collision shapes.

Both links hang from the base by fixed joints, so the shapes are placed once, at rest.
`Body.depth` says how far points are inside (> 0) and the way out (the outward normal of
the nearest face of the box, or the sphere's radius): what the compiler keeps the hand
out of and what `verify` measures.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .arm_chain import Side
from .errors import AvatarError
from .hand import FINGERS
from .model import Avatar

Arr = NDArray[np.float64]
#: The frames of a finger that stand for its solid parts, base to tip.
FINGER_FRAMES = ("knuckle", "proximal", "middle", "distal", "tip")


def hand_point_names(side: Side) -> tuple[str, ...]:
    """The frames that stand for one hand's solid parts: the palm centre, then every
    finger joint and fingertip."""
    return (f"{side}_palm", *(f"{side}_{f}_{k}" for f in FINGERS for k in FINGER_FRAMES))


class Body:
    """The torso box and the cranium sphere of one avatar, in the avatar frame."""

    def __init__(self, avatar: Avatar) -> None:
        if "torso" not in avatar.boxes or "cranium" not in avatar.spheres:
            raise AvatarError(f"{avatar.source}: the body needs a torso box and a cranium sphere")
        rotations, positions = avatar.frame_poses(np.asarray(avatar.rest_q)[None])
        torso, cranium = avatar.frame_index("torso"), avatar.frame_index("cranium")
        self.torso_centre: Arr = positions[0, torso]
        self.torso_rotation: Arr = rotations[0, torso]
        self.torso_half: Arr = np.asarray(avatar.boxes["torso"], dtype=np.float64) / 2.0
        self.head_centre: Arr = positions[0, cranium]
        self.head_radius = float(avatar.spheres["cranium"])

    def distance(self, points: Arr) -> Arr:
        """How far points (..., 3) are from the body (m; 0 inside)."""
        p = np.asarray(points, dtype=np.float64)
        local = (p - self.torso_centre) @ self.torso_rotation
        to_box = np.linalg.norm(np.maximum(np.abs(local) - self.torso_half, 0.0), axis=-1)
        to_head = np.maximum(np.linalg.norm(p - self.head_centre, axis=-1) - self.head_radius, 0.0)
        return np.asarray(np.minimum(to_box, to_head))

    def depth(self, points: Arr) -> tuple[Arr, Arr, Arr]:
        """For points (..., 3): how deep each is inside the body (m, negative outside),
        the outward direction (..., 3) that takes it out fastest, and whether that is the
        head (True) or the torso."""
        p = np.asarray(points, dtype=np.float64)
        local = (p - self.torso_centre) @ self.torso_rotation  # in the torso's frame
        room = self.torso_half - np.abs(local)
        axis = np.argmin(room, axis=-1)
        into_box = np.take_along_axis(room, axis[..., None], axis=-1)[..., 0]
        sign = np.sign(np.take_along_axis(local, axis[..., None], axis=-1)[..., 0])
        sign = np.where(sign == 0.0, 1.0, sign)
        box_out = np.moveaxis(self.torso_rotation[:, axis], 0, -1) * sign[..., None]
        radial = p - self.head_centre
        distance = np.linalg.norm(radial, axis=-1)
        into_head = self.head_radius - distance
        head_out = radial / np.maximum(distance, 1e-12)[..., None]
        head = into_head > into_box
        depth = np.where(head, into_head, into_box)
        out = np.where(head[..., None], head_out, box_out)
        return np.asarray(depth), np.asarray(out), np.asarray(head)


def hand_surface(points: Arr, palm_normal: Arr, half_thickness: float) -> Arr:
    """The hand's solid points (..., 1 + H, 3) from the frames of `hand_point_names`
    (..., H, 3) and the palm normal (..., 3): the palm's centre replaced by its two
    faces, palm side and back, then the finger joints and tips."""
    p = np.asarray(points, dtype=np.float64)
    n = np.asarray(palm_normal, dtype=np.float64)[..., None, :] * half_thickness
    centre = p[..., :1, :]
    return np.concatenate([centre + n, centre - n, p[..., 1:, :]], axis=-2)

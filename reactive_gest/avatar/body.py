"""The solid body: the torso's box and the cranium's sphere, the avatar's collision shapes.

Both links hang from the base by fixed joints, so the shapes are placed once, at rest.
`Body.depth` says how far points are inside (> 0) and the way out (the outward normal of
the nearest face of the box, or the sphere's radius): what the compiler keeps the hand
out of and what `verify` measures.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from .arm_chain import Side
from .errors import AvatarError
from .hand import FINGERS

if TYPE_CHECKING:  # the avatar holds its body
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
        # the same in plain floats, for `clear_of`
        self._centre: list[float] = self.torso_centre.tolist()
        self._rotation: list[list[float]] = self.torso_rotation.tolist()
        self._half: list[float] = self.torso_half.tolist()
        self._head: list[float] = self.head_centre.tolist()

    def distance(self, points: Arr) -> Arr:
        """How far points (..., 3) are from the body (m; 0 inside)."""
        p = np.asarray(points, dtype=np.float64)
        local = (p - self.torso_centre) @ self.torso_rotation
        to_box = np.linalg.norm(np.maximum(np.abs(local) - self.torso_half, 0.0), axis=-1)
        to_head = np.maximum(np.linalg.norm(p - self.head_centre, axis=-1) - self.head_radius, 0.0)
        return np.asarray(np.minimum(to_box, to_head))

    def _inside(self, p: Arr) -> tuple[Arr, Arr, Arr, Arr]:
        """For points (..., 3): their coordinates in the torso's frame, the room left to
        each pair of the box's faces, their offset from the head's centre and how deep
        they are in the head."""
        local = (p - self.torso_centre) @ self.torso_rotation  # in the torso's frame
        room = self.torso_half - np.abs(local)
        radial = p - self.head_centre
        into_head = self.head_radius - np.linalg.norm(radial, axis=-1)
        return local, room, radial, into_head

    def depths(self, points: Arr) -> Arr:
        """How deep points (..., 3) are inside the body (m; negative outside: minus the
        distance to the box's nearest face plane or to the sphere)."""
        _, room, _, into_head = self._inside(np.asarray(points, dtype=np.float64))
        return np.asarray(np.maximum(np.min(room, axis=-1), into_head))

    def depth(self, points: Arr) -> tuple[Arr, Arr, Arr]:
        """For points (..., 3): how deep each is inside the body (m, negative outside),
        the outward direction (..., 3) that takes it out fastest, and whether that is the
        head (True) or the torso."""
        local, room, radial, into_head = self._inside(np.asarray(points, dtype=np.float64))
        axis = np.argmin(room, axis=-1)
        into_box = np.take_along_axis(room, axis[..., None], axis=-1)[..., 0]
        sign = np.sign(np.take_along_axis(local, axis[..., None], axis=-1)[..., 0])
        sign = np.where(sign == 0.0, 1.0, sign)
        box_out = np.moveaxis(self.torso_rotation[:, axis], 0, -1) * sign[..., None]
        distance = self.head_radius - into_head
        head_out = radial / np.maximum(distance, 1e-12)[..., None]
        head = into_head > into_box
        depth = np.where(head, into_head, into_box)
        out = np.where(head[..., None], head_out, box_out)
        return np.asarray(depth), np.asarray(out), np.asarray(head)

    def way_out(self, p: Sequence[float]) -> tuple[float, float, float]:
        """`depth`'s way out for one point (3 floats), in plain floats (the arm loop's
        damper asks it of a few points every step)."""
        c, r, half = self._centre, self._rotation, self._half
        dx, dy, dz = p[0] - c[0], p[1] - c[1], p[2] - c[2]
        best, axis, sign = math.inf, 0, 1.0
        for k in range(3):  # the box's k-th axis is the rotation's k-th column
            local = r[0][k] * dx + r[1][k] * dy + r[2][k] * dz
            room = half[k] - abs(local)
            if room < best:
                best, axis, sign = room, k, (-1.0 if local < 0.0 else 1.0)
        h = self._head
        hx, hy, hz = p[0] - h[0], p[1] - h[1], p[2] - h[2]
        distance = math.sqrt(hx * hx + hy * hy + hz * hz)
        if self.head_radius - distance > best:
            s = 1.0 / max(distance, 1e-12)
            return (hx * s, hy * s, hz * s)
        return (r[0][axis] * sign, r[1][axis] * sign, r[2][axis] * sign)

    def clear_of(self, p: Sequence[float]) -> float:
        """A lower bound of how far one point (3 floats) is from the body (m; 0 inside):
        the least of its distances to the box's face planes and to the sphere, in plain
        floats (the test the arm loop makes every step)."""
        c, r, half = self._centre, self._rotation, self._half
        dx, dy, dz = p[0] - c[0], p[1] - c[1], p[2] - c[2]
        out_of_box = max(
            abs(r[0][k] * dx + r[1][k] * dy + r[2][k] * dz) - half[k] for k in range(3)
        )
        to_head = math.dist(p, self._head) - self.head_radius
        return max(min(out_of_box, to_head), 0.0)


def hand_surface(points: Arr, palm_normal: Arr, half_thickness: float) -> Arr:
    """The hand's solid points (..., 1 + H, 3) from the frames of `hand_point_names`
    (..., H, 3) and the palm normal (..., 3): the palm's centre replaced by its two
    faces, palm side and back, then the finger joints and tips."""
    p = np.asarray(points, dtype=np.float64)
    n = np.asarray(palm_normal, dtype=np.float64)[..., None, :] * half_thickness
    centre = p[..., :1, :]
    return np.concatenate([centre + n, centre - n, p[..., 1:, :]], axis=-2)


#: How far a finger joint may move (rad) before the hand's points are placed again: a
#: fingertip moves under 5 mm.
_SHAPE_STEP = 0.05


class HandSolid:
    """One hand's solid points in its hand frame (the palm centre's frame, the arm chain's
    end), as `hand_surface` makes them, for the finger angles set in `angles` (the hand
    chain's 20, in its order). Placed again only once a finger joint has moved by
    `_SHAPE_STEP` since they were last placed."""

    def __init__(self, avatar: Avatar, side: Side) -> None:
        tree = avatar.tree
        names = hand_point_names(side)
        palm = tree.index[names[0]]
        self._tree, self._base = tree, tree.links[palm].parent
        self._links = [tree.index[n] for n in names]
        self._palm_rotation = tree.links[palm].rotation  # the palm's frame in its parent's
        self._q = np.array(avatar.rest_q, dtype=np.float64)[None]
        self._hand = list(avatar.hand_indices(side))
        self._mimic = avatar.apply_mimic
        self._half = float(avatar.boxes[f"{side}_palm"][2]) / 2.0
        self.angles: Sequence[float] = self._q[0, self._hand].tolist()
        self._placed: list[float] = []
        self._points: Arr = np.zeros((0, 3))
        stretched = np.clip(
            np.zeros(len(self._hand)), avatar.q_min[self._hand], avatar.q_max[self._hand]
        )
        #: how far from the palm centre a point of the hand can be (m): the stretched
        #: hand's furthest
        self.reach = float(np.max(np.linalg.norm(self._place(stretched), axis=1)))

    def points(self) -> Arr:
        """The solid points (K, 3) for `angles`."""
        angles = list(self.angles)
        placed = self._placed
        if not placed or max(abs(a - b) for a, b in zip(angles, placed, strict=True)) > _SHAPE_STEP:
            self._points = self._place(angles)
            self._placed = angles
        return self._points

    def _place(self, angles: Sequence[float] | Arr) -> Arr:
        q = self._q.copy()
        q[0, self._hand] = angles
        frames = self._tree.relative_points(self._mimic(q), self._base, self._links)[0]
        local = (frames - frames[0]) @ self._palm_rotation  # into the palm's frame
        return hand_surface(local, np.array([0.0, 0.0, 1.0]), self._half)

"""The compiler's `Geometry` on the avatar model: sign space, hand shapes, orientations."""

from __future__ import annotations

from collections.abc import Sequence
from functools import cached_property

import numpy as np

from ..avatar import (
    Avatar,
    SignSpace,
    hand_angles,
    metacarpus_direction,
    orientation_target,
    palm_normal,
)
from ..avatar.body import Body, hand_point_names, hand_surface
from ..avatar.hand import REST_HAND
from ..avatar.space import OTHER_ARM
from ..qsl import ast
from ..score.model import Side, Vec3
from .models import HandInBody, Located


def _vec(a: object) -> Vec3:
    v = np.asarray(a, dtype=np.float64).reshape(3)
    return (float(v[0]), float(v[1]), float(v[2]))


class AvatarGeometry:
    """QSL words to numbers for one avatar (height, dominant hand)."""

    def __init__(self, avatar: Avatar) -> None:
        self.avatar = avatar
        self.space = SignSpace(avatar)

    def locate(
        self,
        location: ast.Location,
        side: Side,
        here: Vec3 | None = None,
        other_arm: Sequence[float] | None = None,
    ) -> Located:
        start = None if here is None else np.asarray(here, dtype=np.float64)
        posture = None
        if other_arm is not None and self.on_other_arm(location):
            posture = np.array(self.avatar.rest_q, dtype=np.float64)
            other: Side = "left" if side == "right" else "right"
            posture[list(self.avatar.arm_indices(other))] = other_arm
        found = self.space.resolve(location, side, q=posture, here=start)
        approach = surface = None
        if isinstance(location, ast.BodyPoint):
            at, towards = self.space.approach(location, side, posture)
            approach, surface = _vec(towards), _vec(at)
        return Located(
            _vec(found.position),
            bool(found.reachable),
            _vec(found.nearest),
            found.label,
            approach,
            surface,
        )

    def reaches(self, side: Side, position: Vec3) -> bool:
        return self.space.is_reachable(side, np.asarray(position, dtype=np.float64))

    def on_other_arm(self, location: ast.Location) -> bool:
        return isinstance(location, ast.BodyPoint) and location.body_location in OTHER_ARM

    def hand(self, configuration: ast.Configuration, side: Side) -> tuple[float, ...]:
        return tuple(float(a) for a in hand_angles(configuration, side))

    def far_from_body(self, side: Side, palm: Vec3) -> bool:
        away = float(self._body.distance(np.asarray(palm, dtype=np.float64)))
        return away > self._hand_extent[side]

    def hand_in_body(self, side: Side, arm: Sequence[float], hand: Sequence[float]) -> HandInBody:
        q = np.array(self.avatar.rest_q, dtype=np.float64)
        q[list(self.avatar.arm_indices(side))] = arm
        q[list(self.avatar.hand_indices(side))] = hand
        rotations, positions = self.avatar.frame_poses(self.avatar.apply_mimic(q)[None])
        frames = positions[0, self._hand_points[side]]
        normal = rotations[0, self._hand_points[side][0]][:, 2]
        half = float(self.avatar.boxes[f"{side}_palm"][2]) / 2.0
        points = hand_surface(frames, normal, half)
        centre = frames[0]
        depth, out, _ = self._body.depth(points)
        return HandInBody(centre, points, depth, out)

    def orient(self, orientation: ast.Orientation) -> tuple[Vec3, Vec3]:
        palm, metacarpus = orientation_target(orientation)
        return _vec(palm), _vec(metacarpus)

    def rest_hand_position(self, side: Side) -> Vec3:
        return self._rest_palms[side]

    def rest_hand(self) -> tuple[float, ...]:
        return tuple(float(a) for a in np.asarray(REST_HAND).reshape(-1))

    def rest_orientation(self, side: Side) -> tuple[Vec3, Vec3]:
        arm = self.avatar.arm(side)
        rotation = arm.fk(arm.rest).rotation
        return _vec(palm_normal(rotation)), _vec(metacarpus_direction(rotation))

    @cached_property
    def _body(self) -> Body:
        return Body(self.avatar)

    @cached_property
    def _hand_extent(self) -> dict[Side, float]:
        """How far from its palm centre a point of the hand can be (m): the stretched
        hand's farthest point, and a centimetre for the fingers' flesh."""
        q = np.array(self.avatar.rest_q, dtype=np.float64)
        out: dict[Side, float] = {}
        sides: tuple[Side, Side] = ("left", "right")
        for side in sides:
            q[list(self.avatar.hand_indices(side))] = 0.0
        positions = self.avatar.frame_poses(self.avatar.apply_mimic(q)[None])[1][0]
        for side in sides:
            points = positions[self._hand_points[side]]
            out[side] = float(np.max(np.linalg.norm(points - points[0], axis=1))) + 0.01
        return out

    @cached_property
    def _hand_points(self) -> dict[Side, list[int]]:
        return {
            side: [self.avatar.frame_index(n) for n in hand_point_names(side)]
            for side in ("left", "right")
        }

    @cached_property
    def _rest_palms(self) -> dict[Side, Vec3]:
        out: dict[Side, Vec3] = {}
        for side in ("left", "right"):
            arm = self.avatar.arm(side)
            out[side] = _vec(arm.fk(arm.rest).position)
        return out

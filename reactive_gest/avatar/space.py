"""The qualitative sign space (paper 4.2.1): QSL locations resolved to palm-centre targets.

``point(direction, distance)`` lies at ``origin + unit(direction) * fraction * reach``,
with the sign-space origin a frame of the avatar (in front of the lower chest) and
``reach`` that of the acting arm. ``point(near|contact, body-location[, direction])``
lies off the body location's frame along its outward normal (or the given approach
direction): ``contact`` puts the palm surface on the skin (half a palm thickness out),
``near`` leaves one more palm thickness. Paired locations take the acting arm's side
unless the direction's lateral word names one; arm locations are on the other arm.
``point(here, direction, size)`` lies one step of ``size`` (a fraction of the reach) from
where the hand is when its movement starts, which the caller passes as ``here``.
Every answer says whether the arm can put its palm centre there (reach.py).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..qsl.ast import BodyPoint, Direction, Location, RelativePoint, SpacePoint
from ..qsl.formatter import format_location
from .arm_chain import SIDES, Side
from .errors import AvatarError
from .model import BODY_LOCATIONS, Avatar
from .reach import ReachResult, reach

Arr = NDArray[np.float64]

#: Distances as fractions of the acting arm's reach from the sign-space origin.
DISTANCE_FRACTIONS: dict[str, float] = {
    "proximal": 0.15,
    "medial": 0.30,
    "distal": 0.50,
    "extended": 0.80,
}
DEFAULT_DISTANCE = "medial"
#: Steps of ``point(here, direction, size)`` as fractions of the acting arm's reach
#: (about 6, 12 and 22 cm on the default avatar): a small, plain and large movement of
#: HamNoSys and of everyday signing.
SIZE_FRACTIONS: dict[str, float] = {"small": 0.09, "medium": 0.18, "large": 0.33}
DEFAULT_SIZE = "medium"
PAIRED = ("ear", "eye", "temple", "cheek", "shoulder")
OTHER_ARM = ("arm", "elbow", "forearm", "wrist", "hand")
_CACHE_LIMIT = 4096


@dataclass(frozen=True)
class ResolvedLocation:
    """A location as a target for the palm centre (world, m), and whether it is reachable."""

    position: Arr
    reachable: bool
    nearest: Arr  # the reachable point nearest ``position`` (equal to it when reachable)
    label: str  # the location as QSL writes it, e.g. ``point(left, extended)``
    q: Arr  # an arm posture (7,) that puts the palm centre at ``nearest``


def _opposite(side: Side) -> Side:
    return "left" if side == "right" else "right"


class SignSpace:
    """Resolves QSL locations for one avatar; answers are cached per location and side."""

    def __init__(self, avatar: Avatar) -> None:
        self.avatar = avatar
        rest = avatar.frame_poses(np.asarray(avatar.rest_q)[None])
        self._rest_rot, self._rest_pos = rest[0][0], rest[1][0]
        self.origin: Arr = self._rest_pos[avatar.frame_index("sign_space_origin")]
        self._cache: dict[tuple[object, ...], ResolvedLocation] = {}

    def point(self, direction: Direction, distance: str | None, side: Side) -> Arr:
        """The target of ``point(direction, distance)`` for the arm on ``side``."""
        name = distance or DEFAULT_DISTANCE
        if name not in DISTANCE_FRACTIONS:
            raise AvatarError(f"{name!r} is not a distance ({', '.join(DISTANCE_FRACTIONS)})")
        if not direction.words:
            raise AvatarError(f"{direction.span}: a point needs a direction")
        fraction = DISTANCE_FRACTIONS[name]
        reach_m = self.avatar.arm(side).reach
        return np.asarray(self.origin + np.array(direction.vector) * fraction * reach_m)

    def body_frame(self, location: BodyPoint, side: Side) -> str:
        """The avatar frame a body location names for the arm on ``side``."""
        name = location.body_location.replace("-", "_")
        if name not in BODY_LOCATIONS:
            raise AvatarError(f"{location.span}: {location.body_location!r} is not a body location")
        if name in OTHER_ARM:
            return f"{name}_{_opposite(side)}"
        if name in PAIRED:
            lateral = location.direction.lateral if location.direction else None
            return f"{name}_{lateral or side}"
        return name

    def approach(self, location: BodyPoint, side: Side, q: Arr | None = None) -> tuple[Arr, Arr]:
        """Where a body location is (its frame at pose q, default rest) and the direction
        the hand comes to it from: the frame's outward normal, or the direction given."""
        frame = self.avatar.frame_index(self.body_frame(location, side))
        if q is None:
            rot, pos = self._rest_rot[frame], self._rest_pos[frame]
        else:
            rots, poss = self.avatar.frame_poses(np.asarray(q, dtype=np.float64)[None])
            rot, pos = rots[0, frame], poss[0, frame]
        approach = rot[:, 2]
        d = location.direction
        if d is not None:
            paired = location.body_location in PAIRED
            words = Direction(None if paired else d.lateral, d.sagittal, d.vertical)
            if words.words:
                approach = np.array(words.vector)
        return np.asarray(pos), np.asarray(approach)

    def body_target(self, location: BodyPoint, side: Side, q: Arr | None = None) -> Arr:
        """Palm-centre target of ``point(near|contact, body-location[, direction])``."""
        pos, approach = self.approach(location, side, q)
        thickness = float(self.avatar.boxes.get(f"{side}_palm", np.zeros(3))[2])
        if location.proximity not in ("near", "contact"):
            raise AvatarError(f"{location.span}: {location.proximity!r} is not near or contact")
        gap = thickness / 2.0 + (thickness if location.proximity == "near" else 0.0)
        return np.asarray(pos + approach * gap)

    def step(self, location: RelativePoint, side: Side, here: Arr) -> Arr:
        """The target of ``point(here[, direction[, size]])`` from the place ``here``."""
        if location.direction is None:
            return np.asarray(here, dtype=np.float64)
        name = location.size or DEFAULT_SIZE
        if name not in SIZE_FRACTIONS:
            raise AvatarError(f"{name!r} is not a size ({', '.join(SIZE_FRACTIONS)})")
        length = SIZE_FRACTIONS[name] * self.avatar.arm(side).reach
        return np.asarray(here + np.array(location.direction.vector) * length)

    def target(
        self, location: Location, side: Side, q: Arr | None = None, here: Arr | None = None
    ) -> Arr:
        """Palm-centre target of any location (body locations at pose q, default rest;
        a relative location from the place ``here``)."""
        if side not in SIDES:
            raise AvatarError(f"side {side!r} is not 'left' or 'right'")
        if isinstance(location, SpacePoint):
            return self.point(location.direction, location.distance, side)
        if isinstance(location, RelativePoint):
            if here is None:
                raise AvatarError(f"{location.span}: point(here) needs the place it starts from")
            return self.step(location, side, np.asarray(here, dtype=np.float64))
        return self.body_target(location, side, q)

    def resolve(
        self, location: Location, side: Side, q: Arr | None = None, here: Arr | None = None
    ) -> ResolvedLocation:
        """The location's target, whether the arm on ``side`` reaches it, and the nearest."""
        key = (
            location,
            side,
            None if q is None else np.asarray(q, dtype=np.float64).tobytes(),
            None if here is None else np.asarray(here, dtype=np.float64).tobytes(),
        )
        found = self._cache.get(key)
        if found is None:
            position = self.target(location, side, q, here)
            start = None
            if q is not None:
                start = np.asarray(q, dtype=np.float64)[list(self.avatar.arm_indices(side))]
            result = self.query(side, position, start)
            found = ResolvedLocation(
                position, result.reachable, result.nearest, format_location(location), result.q
            )
            if len(self._cache) >= _CACHE_LIMIT:
                self._cache.clear()
            self._cache[key] = found
        return found

    def query(self, side: Side, position: Arr, start: Arr | None = None) -> ReachResult:
        """Nearest reachable palm-centre position to ``position`` for the arm on ``side``,
        searching first from the arm posture ``start`` (7,) if given."""
        return reach(self.avatar.arm(side), np.asarray(position, dtype=np.float64), start)

    def is_reachable(self, side: Side, position: Arr) -> bool:
        """Can the arm on ``side`` put its palm centre at ``position``?"""
        return self.query(side, position).reachable
